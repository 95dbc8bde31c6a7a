# module locate: the robot's belief over where a node is (grid x heights), from binned readings, the
# floor plan's walls and an unknown log-distance law marginalised in closed form (docs/models.md).
rftaxis_module(locate SOURCES belief.cpp wall_counts.cpp DEPS core world radio)
