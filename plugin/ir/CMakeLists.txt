gilab_add_plugin(ir ir.cpp)
