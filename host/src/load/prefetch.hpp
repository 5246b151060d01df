// Reading ahead. The loader builds a scene in the order it is written, one element at a time;
// the files it names (meshes, texture images) are most of a production scene's load time and
// do not depend on that order. So they are read and parsed on the other cores from the start,
// and the loader takes each one where it would have read it, waiting only if it is not ready
// (or reading it there itself if no core has begun it yet).
// Only files named plainly (a filename the XML gives as written, found on the search path) are
// read ahead. A file that fails to read here is left to the loader, which reads it again at
// its place in the scene and reports the error as ever: errors never come from here.
#pragma once

#include "io/image_types.hpp"
#include "load/xml.hpp"
#include "model/scene.hpp"

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace gilab {

class FilePrefetch {
  public:
    enum class Kind { Obj, Ply, Serialized, Image };
    explicit FilePrefetch(const XmlScene& xml);
    ~FilePrefetch(); // stops the readers and waits for the files being read
    FilePrefetch(const FilePrefetch&) = delete;
    FilePrefetch& operator=(const FilePrefetch&) = delete;

    // What was read ahead for a resolved path (and a serialized file's mesh index), or nothing:
    // the caller reads the file itself. A file named twice is handed out twice.
    std::optional<Mesh> mesh(Kind kind, const std::string& path, int shape_index,
                             bool* face_normals);
    std::optional<TexturePixels> pixels(const std::string& path);

  private:
    struct Item {
        Kind kind;
        std::string path;
        int shape_index = 0;
        SourceLoc loc;
        int uses = 0;              // times the scene names it
        std::atomic<int> state{0}; // 0 waiting, 1 being read, 2 done
        bool ok = false;           // done and read without error
        bool face_normals = false; // a serialized mesh stored flat
        Mesh mesh;
        TexturePixels pixels;
    };
    void collect(const XmlNode& n);
    void add(Kind kind, const XmlNode& n, int shape_index);
    Item* find(Kind kind, const std::string& path, int shape_index);
    void run(Item& item);  // reads it if nobody has begun it
    void wait(Item& item); // until it is done
    void read(Item& item) const;

    const XmlScene& xml_;
    std::vector<std::unique_ptr<Item>> items_;
    std::map<std::tuple<Kind, std::string, int>, Item*> by_name_;
    std::atomic<size_t> next_{0};
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::condition_variable done_;
    std::vector<std::thread> readers_;
};

} // namespace gilab
