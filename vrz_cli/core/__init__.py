"""Pure numpy: math, skeletons, skinning, meshes, retargeting, IK. No pxr, no file I/O."""
