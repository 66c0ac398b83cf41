# examples — filled in by its component.
