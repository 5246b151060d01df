gilab_add_plugin(volpath volpath.cpp)
