gilab_add_plugin(bdpt bdpt.cpp)
