# module world: the floor plan as a robot meets it — what blocks it (walls, map cells, bounds),
# swept-disc contact, grids and the navigation planner. Depends on core only.
rftaxis_module(world
  SOURCES
    grid.cpp
    floor_plan.cpp
    grid_edges.cpp
    grid_planner.cpp
    costmap.cpp
  DEPS core)
