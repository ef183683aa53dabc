"""The built-in sphfw plugins, one module per method, registered through entry points."""
