// A plugin built for an interface version the host does not implement: must be refused.
#include <gilab/gilab_api.h>
extern "C" __attribute__((visibility("default"))) uint32_t gilab_plugin_api_version(void) {
    return GILAB_API_VERSION + 41;
}
extern "C" __attribute__((visibility("default"))) int gilab_plugin_register(gl_registry*) {
    return GL_ERROR;
}
