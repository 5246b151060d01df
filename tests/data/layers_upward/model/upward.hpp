// An include that runs upward: check_layers.cmake must refuse it.
#include "render/film.hpp"
