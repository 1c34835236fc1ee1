# filled in by the foundation
