DEAL_II_PICKUP_TESTS()
mpmcd_lock_test_variants()
