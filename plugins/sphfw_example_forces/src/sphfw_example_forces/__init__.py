"""A new sphfw family, ``extra_forces``, declared by a package outside sphfw, with two plugins."""
