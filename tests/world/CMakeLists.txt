# tests of module world
rftaxis_test(world_floor_plan_test SOURCES floor_plan_test.cpp LIBS rftaxis::world)
