// Plugins build against the gilab host interface only (plugin/sdk/include/gilab).
#error                                                                                             \
    "gilab plugins may not include OpenImageIO/imagebuf.h: ask the host through gilab_api.h instead"
