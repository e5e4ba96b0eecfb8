"""glTF 2.0: reading, writing, meshopt, the Khronos validator, characters."""
