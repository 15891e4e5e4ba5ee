DEAL_II_PICKUP_TESTS()
mpmcd_setup_tests()
