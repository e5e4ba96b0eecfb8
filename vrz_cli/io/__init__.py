"""File formats: BVH, glTF, textures, atomic output."""
