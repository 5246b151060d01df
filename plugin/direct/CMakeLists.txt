gilab_add_plugin(direct direct.cpp)
