shard_test(test_dem SOURCES test_dem.cpp test_approach_bound.cpp DEPS shard_dem LABELS unit)
