"""Request and response bodies, in families: ``*Create`` comes in, ``*Public`` goes out."""
