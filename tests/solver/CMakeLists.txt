# tests for solver: added with rig_test()
