# tests for db: added with rig_test()
