"""Tests of the digital twin (``sitetwin.twin``)."""
