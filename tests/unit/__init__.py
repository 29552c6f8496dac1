"""Unit tier: the library and the tools, in-process."""
