gilab_add_plugin(rsm rsm.cpp)
