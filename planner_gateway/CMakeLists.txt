# planner_gateway — filled in by its component.
