gilab_add_plugin(ptracer ptracer.cpp)
