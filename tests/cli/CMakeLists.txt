# tests for cli: added with rig_test()
