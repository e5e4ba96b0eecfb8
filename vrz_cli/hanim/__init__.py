"""H-Anim (ISO/IEC 19774): tables, names, presets, mapping files, reference skeletons."""
