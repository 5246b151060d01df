#include "load/prefetch.hpp"

#include "io/image_io.hpp"
#include "load/mesh_io.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace gilab {

namespace {

// An attribute as written, without marking it read (the loader's checks of unread attributes
// see the tree as if nothing had looked at it).
const std::string* peek(const XmlNode& n, const std::string& name) {
    for (const auto& [k, v] : n.attrs)
        if (k == name) return &v;
    return nullptr;
}

// The value of the child <TAG name="NAME" value="..."/>, if there is one.
const std::string* child_value(const XmlNode& n, const char* tag, const char* name) {
    for (const XmlNode& c : n.children) {
        const std::string* nm = peek(c, "name");
        if (c.tag == tag && nm && *nm == name) return peek(c, "value");
    }
    return nullptr;
}

} // namespace

FilePrefetch::FilePrefetch(const XmlScene& xml) : xml_(xml) {
    collect(xml.root);
    if (items_.size() < 2) return; // nothing to overlap
    if (std::any_of(items_.begin(), items_.end(),
                    [](const auto& i) { return i->kind == Kind::Image; }))
        start_loading_image_io(); // its 0.3 s overlap the meshes
    unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    size_t readers = std::min<size_t>(std::max(1u, cores - 1), items_.size());
    try {
        for (size_t r = 0; r < readers; ++r)
            readers_.emplace_back([this] {
                for (size_t i; !stop_ && (i = next_.fetch_add(1)) < items_.size();)
                    run(*items_[i]);
            });
    } catch (const std::system_error&) {
        // no more threads to be had: the walk reads what the readers started do not
    }
}

FilePrefetch::~FilePrefetch() {
    stop_ = true;
    for (std::thread& t : readers_)
        t.join();
}

void FilePrefetch::collect(const XmlNode& n) {
    for (const XmlNode& c : n.children) {
        const std::string* type = peek(c, "type");
        if (type && c.tag == "shape") {
            if (*type == "obj") add(Kind::Obj, c, 0);
            if (*type == "ply") add(Kind::Ply, c, 0);
            if (*type == "serialized") {
                const std::string* index = child_value(c, "integer", "shape_index");
                if (!index) index = child_value(c, "integer", "shapeIndex");
                char* end = nullptr;
                long i = index ? std::strtol(index->c_str(), &end, 10) : 0;
                if (!index || (end && *end == 0)) add(Kind::Serialized, c, int(i));
            }
        } else if (type && ((c.tag == "texture" && *type == "bitmap") ||
                            (c.tag == "emitter" && *type == "envmap"))) {
            add(Kind::Image, c, 0);
        }
        collect(c);
    }
}

void FilePrefetch::add(Kind kind, const XmlNode& n, int shape_index) {
    const std::string* name = child_value(n, "string", "filename");
    if (!name || name->empty() || name->find('$') != std::string::npos) return;
    std::string path;
    try {
        path = find_scene_file(*name, n.loc.file, xml_.search_dirs, n.loc);
    } catch (const std::exception&) {
        return; // the loader says so, where the scene names it
    }
    if (Item* known = find(kind, path, shape_index)) {
        ++known->uses;
        return;
    }
    auto item = std::make_unique<Item>();
    item->kind = kind;
    item->path = path;
    item->shape_index = shape_index;
    item->loc = n.loc;
    item->uses = 1;
    by_name_[{kind, path, shape_index}] = item.get();
    items_.push_back(std::move(item));
}

FilePrefetch::Item* FilePrefetch::find(Kind kind, const std::string& path, int shape_index) {
    auto it = by_name_.find({kind, path, shape_index});
    return it == by_name_.end() ? nullptr : it->second;
}

void FilePrefetch::read(Item& item) const {
    try {
        switch (item.kind) {
        case Kind::Obj:
            item.mesh = load_obj(item.path, item.loc);
            break;
        case Kind::Ply:
            item.mesh = load_ply(item.path, item.loc);
            break;
        case Kind::Serialized:
            item.mesh = load_serialized(item.path, item.shape_index, item.loc, &item.face_normals);
            break;
        case Kind::Image:
            item.pixels = read_texture_pixels(item.path, item.loc);
            break;
        }
        item.ok = true;
    } catch (...) {
        item.ok = false; // read again by the loader, which reports it
    }
}

void FilePrefetch::run(Item& item) {
    int waiting = 0;
    if (!item.state.compare_exchange_strong(waiting, 1)) return;
    read(item);
    std::lock_guard<std::mutex> lock(mutex_);
    item.state = 2;
    done_.notify_all();
}

void FilePrefetch::wait(Item& item) {
    run(item); // not begun: read here rather than wait for a reader to reach it
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return item.state == 2; });
}

std::optional<Mesh> FilePrefetch::mesh(Kind kind, const std::string& path, int shape_index,
                                       bool* face_normals) {
    Item* item = find(kind, path, shape_index);
    if (!item || item->uses == 0) return std::nullopt;
    wait(*item);
    if (!item->ok) return std::nullopt;
    if (face_normals) *face_normals = item->face_normals;
    return --item->uses == 0 ? std::move(item->mesh) : item->mesh;
}

std::optional<TexturePixels> FilePrefetch::pixels(const std::string& path) {
    Item* item = find(Kind::Image, path, 0);
    if (!item || item->uses == 0) return std::nullopt;
    wait(*item);
    if (!item->ok) return std::nullopt;
    return --item->uses == 0 ? std::move(item->pixels) : item->pixels;
}

} // namespace gilab
