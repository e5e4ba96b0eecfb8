"""The only code that imports pxr: the layered asset, schemas, UsdSkel, checks."""
