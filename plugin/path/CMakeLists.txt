gilab_add_plugin(path path.cpp)
