# tests of module world
rftaxis_test(world_planner_test SOURCES grid_planner_test.cpp LIBS rftaxis::world)
