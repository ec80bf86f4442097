"""Tests of the robot fleets (``sitetwin.fleet``)."""
