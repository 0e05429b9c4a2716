"""Structure and mechanics analysis of ring assemblies (SPEC sections 5-7)."""
