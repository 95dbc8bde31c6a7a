# tests of module world
rftaxis_test(world_floor_plan_test SOURCES floor_plan_test.cpp LIBS rftaxis::world)
rftaxis_test(grid_edges_test SOURCES grid_edges_test.cpp LIBS rftaxis::world rftaxis::radio)
rftaxis_test(world_planner_test SOURCES grid_planner_test.cpp LIBS rftaxis::world)
