// `gilab animate`: scene defaults interpolated across frames, the difference between two
// frames' scenes, and the frames' file names.
#pragma once

#include "model/scene.hpp"
#include "render/renderer.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gilab {

// -D name=value for every frame, or name=A:B, A and B numbers or comma lists of as many
// numbers (a point, a colour): linear from A at the first frame to B at the last.
class FrameDefines {
  public:
    explicit FrameDefines(const std::vector<std::string>& defines);
    std::map<std::string, std::string> at(int frame, int frames) const;
    bool animated() const { return !ranges_.empty(); }

  private:
    struct Range {
        std::vector<double> from, to;
    };
    std::map<std::string, std::string> fixed_;
    std::map<std::string, Range> ranges_;
};

// What differs between two frames' scenes when only emitters do; nullopt when anything else
// (a shape, material, sensor, film or integrator setting) differs too.
std::optional<SceneChange> emitters_only_change(const Scene& before, const Scene& after);

// "frames/f_####.exr", 7 -> "frames/f_0007.exr"; without #, "_0007" goes before the extension.
std::string frame_path(const std::string& pattern, int frame);

} // namespace gilab
