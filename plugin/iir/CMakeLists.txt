gilab_add_plugin(iir iir.cpp)
# CGAL (header-only) for the Delaunay triangulation of the VPLs in the light's projection
target_link_libraries(gilab_iir PRIVATE CGAL::CGAL)
