# examples — the demo script and, later, environments and scenarios.
