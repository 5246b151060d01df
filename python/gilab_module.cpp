// gilab's Python module: load a scene, render it with any integrator, measure images with
// the metrics of `gilab compare`, write them with the executable's colour management. Built
// on the same host library as the executable, so that a render equals `gilab render`'s for the
// same scene, integrator, spp and seed.
#include "animate/animate.hpp"
#include "compare/metrics.hpp"
#include "io/image_io.hpp"
#include "load/loader.hpp"
#include "load/scene_export.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"
#include "scene_dict.hpp"
#include "util/error.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace gilab;

namespace {

// One registry per process, as in the executable: plugin libraries stay mapped.
PluginRegistry& registry() {
    static PluginRegistry r;
    return r;
}

// Beside this module first: build/python -> build/plugins, lib/gilab/python -> lib/gilab; then
// the executable's search path ($GILAB_PLUGIN_PATH) and the caller's folders.
std::vector<std::string> plugin_dirs(const std::vector<std::string>& extra) {
    std::vector<std::string> dirs;
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&plugin_dirs), &self) && self.dli_fname) {
        fs::path dir = fs::absolute(self.dli_fname).parent_path();
        dirs.push_back((dir / ".." / "plugins").lexically_normal().string());
        dirs.push_back((dir / "..").lexically_normal().string());
    }
    for (const std::string& d : PluginRegistry::search_path(extra))
        dirs.push_back(d);
    return dirs;
}

struct PyScene {
    std::string path; // the file, or "dict" for a scene built by load_dict
    LoadOptions options;
    std::shared_ptr<const Scene> scene;
};

py::array_t<float> to_array(const Image& img) {
    py::array_t<float> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
    std::memcpy(a.mutable_data(), img.data.data(), img.data.size() * sizeof(float));
    return a;
}

Image from_array(const py::handle& obj, const char* what) {
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 3 || a.shape(2) != 3)
        throw py::value_error(std::string(what) + " must be an array of shape (height, width, 3)");
    Image img;
    img.height = int(a.shape(0));
    img.width = int(a.shape(1));
    img.data.assign(a.data(), a.data() + a.size());
    return img;
}

PyScene py_load(const std::string& path, const std::map<std::string, std::string>& defines,
                bool allow_unused, const std::vector<std::string>& search_dirs,
                bool approximate_unsupported) {
    PyScene s;
    s.path = path;
    s.options.defines = defines;
    s.options.allow_unused = allow_unused;
    s.options.search_dirs = search_dirs;
    s.options.approximate_unsupported = approximate_unsupported;
    s.scene = std::make_shared<Scene>(load_scene(path, s.options));
    return s;
}

DictContext dict_context(const std::vector<std::string>& search_dirs,
                         const std::vector<std::string>& plugin_path) {
    DictContext cx;
    cx.search_dirs = search_dirs;
    registry().load_all(plugin_dirs(plugin_path));
    for (const RegisteredIntegrator& r : registry().integrators())
        cx.integrators.insert(r.desc->name);
    return cx;
}

PyScene py_load_dict(const py::dict& d, bool allow_unused,
                     const std::vector<std::string>& search_dirs, bool approximate_unsupported,
                     const std::vector<std::string>& plugin_path) {
    PyScene s;
    s.path = "dict";
    s.options.allow_unused = allow_unused;
    s.options.search_dirs = search_dirs;
    s.options.approximate_unsupported = approximate_unsupported;
    XmlScene tree = scene_tree_from_dict(d, dict_context(search_dirs, plugin_path));
    s.scene = std::make_shared<Scene>(load_scene_tree(tree, s.path, s.options));
    return s;
}

// Written as Mitsuba 3 XML, meshes as PLY beside it; loaded first, so that a scene gilab
// would refuse is refused here and not written.
void py_dict_to_xml(const py::dict& d, const std::string& path, bool allow_unused,
                    const std::vector<std::string>& search_dirs,
                    const std::vector<std::string>& plugin_path) {
    XmlScene tree = scene_tree_from_dict(d, dict_context(search_dirs, plugin_path));
    LoadOptions o;
    o.allow_unused = allow_unused;
    o.search_dirs = search_dirs;
    load_scene_tree(tree, "dict", o);
    export_scene(tree.root, path);
}

py::dict py_xml_to_dict(const std::string& path, const std::map<std::string, std::string>& defines,
                        const std::vector<std::string>& search_dirs, bool meshes) {
    XmlOptions o;
    o.defines = defines;
    o.search_dirs = search_dirs;
    return dict_from_scene_tree(load_xml_scene(path, o), meshes);
}

// Renders on a worker thread while this one, holding the GIL only to look, watches for
// Python's signals: Ctrl-C (KeyboardInterrupt) cancels the render, which ends within a tile.
// The options gilab.render and gilab.Session share: the executable's --integrator, --spp,
// --seed, --time and --threads, applied to the loaded scene.
struct RenderRequest {
    std::optional<IntegratorDesc> integrator;
    RenderOptions options;

    RenderRequest(const std::optional<std::string>& spec, std::optional<int> spp,
                  std::optional<double> time, int threads, std::optional<uint64_t> seed,
                  bool variance) {
        if (spec) integrator = parse_integrator_spec(*spec);
        if (spp && (*spp < 1 || *spp > (1 << 30)))
            throw py::value_error("spp must be in [1, 2^30]");
        options.threads = threads;
        options.time_budget = time.value_or(0.0);
        options.spp = spp;
        options.seed = seed;
        options.variance = variance;
    }
    RenderRequest(const RenderRequest&) = delete;
    // The scene's plugin loaded and the override checked against the scene.
    void prepare(const Scene& scene, const std::vector<std::string>& plugin_path) const {
        if (integrator) check_integrator_fits(scene, *integrator);
        registry().find_or_load(integrator ? integrator->type : scene.integrator.type,
                                plugin_dirs(plugin_path));
    }
};

// Passes reported from the rendering thread, handed to Python on the watching one: the
// worker leaves the newest (its image developed at most every `interval` seconds).
struct PassMailbox {
    double interval = 1.0;
    std::mutex mutex;
    uint32_t done = 0, total = 0;
    std::optional<Image> image;
    bool fresh = false;
    std::chrono::steady_clock::time_point last_develop =
        std::chrono::steady_clock::now() - std::chrono::hours(1);

    void post(uint32_t d, uint32_t t, const std::function<Image()>& develop) {
        auto now = std::chrono::steady_clock::now();
        std::optional<Image> img;
        if (now - last_develop >= std::chrono::duration<double>(interval)) {
            img = develop();
            last_develop = now;
        }
        std::lock_guard<std::mutex> lock(mutex);
        done = d;
        total = t;
        if (img) image = std::move(img);
        fresh = true;
    }
};

py::dict result_dict(const RenderResult& r) {
    py::dict stats;
    stats["integrator"] = r.integrator;
    py::dict params;
    for (const auto& [k, v] : r.params)
        params[py::str(k)] = v;
    stats["parameters"] = params;
    stats["seconds"] = r.seconds;
    stats["rays"] = r.rays;
    stats["spp"] = r.spp_done;
    stats["nonfinite"] = r.nonfinite;
    stats["cancelled"] = r.cancelled;
    for (const auto& [k, v] : r.stats)
        stats[py::str(k)] = v;
    py::dict out;
    out["image"] = to_array(r.image);
    out["variance"] =
        r.variance.data.empty() ? py::object(py::none()) : py::object(to_array(r.variance));
    out["stats"] = stats;
    return out;
}

// Runs `job` on a worker thread while this one, holding the GIL only to look, watches for
// Python's signals (Ctrl-C cancels the render, which ends within a tile) and hands passes to
// `progress` (a true result, or an exception, cancels it too).
RenderResult watched(const std::function<RenderResult()>& job, std::atomic<bool>& cancel,
                     PassMailbox& mailbox, const py::object& progress) {
    cancel = false;
    std::optional<py::error_already_set> callback_error;
    auto report_pass = [&] { // false when the callback raised
        uint32_t done, total;
        std::optional<Image> image;
        {
            std::lock_guard<std::mutex> lock(mailbox.mutex);
            if (!mailbox.fresh) return true;
            done = mailbox.done;
            total = mailbox.total;
            image = std::move(mailbox.image);
            mailbox.image.reset();
            mailbox.fresh = false;
        }
        try {
            py::object stop =
                progress(done, total, image ? py::object(to_array(*image)) : py::none());
            if (PyObject_IsTrue(stop.ptr()) == 1) cancel = true;
        } catch (py::error_already_set& e) {
            callback_error = std::move(e);
            cancel = true;
            return false;
        }
        return true;
    };
    std::future<RenderResult> worker = std::async(std::launch::async, job);
    bool interrupted = false;
    {
        py::gil_scoped_release unlocked;
        while (worker.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
            py::gil_scoped_acquire locked;
            if (PyErr_CheckSignals() != 0) {
                interrupted = true;
                cancel = true;
                break;
            }
            if (progress.is_none()) continue;
            if (!report_pass()) break;
        }
        worker.wait();
    }
    if (!interrupted && !callback_error && !progress.is_none()) report_pass(); // the last one
    RenderResult r = worker.get(); // rethrows the render's error, after the worker has finished
    if (interrupted) throw py::error_already_set();
    if (callback_error) throw std::move(*callback_error);
    return r;
}

py::dict py_render(const PyScene& ps, const std::optional<std::string>& integrator,
                   std::optional<int> spp, std::optional<double> time, int threads,
                   std::optional<uint64_t> seed, const std::vector<std::string>& plugin_path,
                   const py::object& progress, double progress_interval, bool variance) {
    RenderRequest req(integrator, spp, time, threads, seed, variance);
    const Scene& scene = *ps.scene;
    req.prepare(scene, plugin_path);
    std::atomic<bool> cancel{false};
    PassMailbox mailbox;
    mailbox.interval = progress_interval;
    RenderOptions ro = req.options;
    ro.allow_unused = ps.options.allow_unused;
    ro.cancel = &cancel;
    ro.integrator = req.integrator ? &*req.integrator : nullptr;
    if (!progress.is_none())
        ro.on_pass = [&](uint32_t d, uint32_t t, const std::function<Image()>& develop) {
            mailbox.post(d, t, develop);
        };
    return result_dict(
        watched([&] { return gilab::render(scene, registry(), ro); }, cancel, mailbox, progress));
}

// An integrator instance kept across the frames of an animation, as `gilab animate` keeps it:
// a frame that differs from the one before in its emitters alone is told to the instance
// (incremental IR updates its VPLs), anything else starts a new one.
class PySession {
  public:
    PySession(const std::optional<std::string>& integrator, std::optional<int> spp,
              std::optional<double> time, int threads, std::optional<uint64_t> seed, bool variance,
              std::vector<std::string> plugin_path, bool allow_unused)
        : req_(integrator, spp, time, threads, seed, variance),
          plugin_path_(std::move(plugin_path)) {
        RenderOptions ro = req_.options;
        ro.cancel = &cancel_;
        ro.integrator = req_.integrator ? &*req_.integrator : nullptr;
        ro.on_pass = [this](uint32_t d, uint32_t t, const std::function<Image()>& develop) {
            if (reporting_) mailbox_.post(d, t, develop);
        };
        ro.allow_unused = allow_unused; // integrator parameters unknown to the plugin: warnings
        session_ = std::make_unique<RenderSession>(registry(), ro);
    }

    py::dict render(const PyScene& ps, const py::object& progress, double progress_interval) {
        req_.prepare(*ps.scene, plugin_path_);
        std::optional<SceneChange> change;
        if (previous_) change = emitters_only_change(*previous_, *ps.scene);
        if (change) change->frame = ++frame_;
        mailbox_.interval = progress_interval;
        reporting_ = !progress.is_none();
        std::shared_ptr<const Scene> scene = ps.scene;
        py::dict out = result_dict(
            watched([&] { return session_->render_frame(*scene, change ? &*change : nullptr); },
                    cancel_, mailbox_, progress));
        previous_ = scene; // kept alive: the next frame is compared with it
        out["stats"]["kept_instance"] = session_->kept_instance();
        return out;
    }

  private:
    RenderRequest req_;
    std::vector<std::string> plugin_path_;
    std::atomic<bool> cancel_{false};
    PassMailbox mailbox_;
    bool reporting_ = false;
    std::unique_ptr<RenderSession> session_;
    std::shared_ptr<const Scene> previous_;
    uint32_t frame_ = 0;
};

py::dict py_metrics(const py::handle& image, const py::handle& reference,
                    const py::handle& reference_variance) {
    Image a = from_array(image, "image"), r = from_array(reference, "reference");
    std::optional<Image> v;
    if (!reference_variance.is_none()) v = from_array(reference_variance, "reference_variance");
    if (a.width != r.width || a.height != r.height)
        throw py::value_error("image and reference differ in size");
    ImageError e = compare_images(a, r, v ? &*v : nullptr);
    py::dict d;
    d["rel_mse"] = e.rel_mse;
    d["rmse"] = e.rmse;
    d["bias"] = e.bias;
    d["ssim"] = e.ssim;
    d["z_fail"] = e.z_fail >= 0 ? py::cast(e.z_fail) : py::none();
    d["nonfinite"] = e.nonfinite;
    return d;
}

py::list py_plugins(const std::vector<std::string>& plugin_path) {
    registry().load_all(plugin_dirs(plugin_path));
    static const char* kTypes[] = {"bool", "int", "float", "string"};
    py::list out;
    for (const RegisteredIntegrator& r : registry().integrators()) {
        py::list params;
        for (uint32_t i = 0; i < r.desc->param_count; ++i) {
            const gl_param_def& p = r.desc->params[i];
            py::dict d;
            d["name"] = p.name;
            d["type"] = p.type >= 0 && p.type < 4 ? kTypes[p.type] : "?";
            d["default"] = p.default_value ? p.default_value : "";
            d["min"] = p.min;
            d["max"] = p.max;
            d["doc"] = p.doc ? p.doc : "";
            params.append(d);
        }
        py::dict d;
        d["name"] = r.desc->name;
        d["doc"] = r.desc->doc ? r.desc->doc : "";
        d["library"] = r.library;
        d["api_version"] = r.api_version;
        d["parameters"] = params;
        out.append(d);
    }
    return out;
}

} // namespace

PYBIND11_MODULE(gilab, m) {
    m.doc() = "gilab: load Mitsuba scenes, render them with gilab's integrators, compare images.";
    m.attr("__version__") = GILAB_VERSION;
    // A scene error carries its file:line:col in the message; other failures are gilab.Error.
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    static py::exception<SceneError> scene_error(m, "SceneError", error.ptr());
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const SceneError& e) {
            scene_error(e.what());
        } catch (const Error& e) {
            error(e.what());
        }
    });

    py::class_<PyScene>(m, "Scene", "A loaded scene file (gilab.load)")
        .def_property_readonly("path", [](const PyScene& s) { return s.path; })
        .def_property_readonly("width", [](const PyScene& s) { return s.scene->film.width; })
        .def_property_readonly("height", [](const PyScene& s) { return s.scene->film.height; })
        .def_property_readonly("component_format",
                               [](const PyScene& s) { return s.scene->film.component_format; })
        .def_property_readonly("spp",
                               [](const PyScene& s) { return s.scene->sampler.sample_count; })
        .def_property_readonly("integrator",
                               [](const PyScene& s) { return s.scene->integrator.type; })
        .def_property_readonly("shape_count",
                               [](const PyScene& s) { return s.scene->shapes.size(); })
        .def_property_readonly("emitter_count",
                               [](const PyScene& s) { return s.scene->emitters.size(); })
        .def_property_readonly("bsdf_count", [](const PyScene& s) { return s.scene->bsdfs.size(); })
        .def_property_readonly(
            "bounds",
            [](const PyScene& s) {
                const Scene& sc = *s.scene;
                return py::make_tuple(
                    py::make_tuple(sc.bounds_lo.x, sc.bounds_lo.y, sc.bounds_lo.z),
                    py::make_tuple(sc.bounds_hi.x, sc.bounds_hi.y, sc.bounds_hi.z));
            })
        .def_property_readonly("source_files",
                               [](const PyScene& s) { return s.scene->source_files; })
        .def("__repr__", [](const PyScene& s) {
            return "<gilab.Scene '" + s.path + "' " + std::to_string(s.scene->film.width) + "x" +
                   std::to_string(s.scene->film.height) + ", " + s.scene->integrator.type + ">";
        });

    m.def("load", &py_load, py::arg("path"),
          py::arg("defines") = std::map<std::string, std::string>{},
          py::arg("allow_unused") = false, py::arg("search_dirs") = std::vector<std::string>{},
          py::arg("approximate_unsupported") = false,
          "Load a Mitsuba scene file (-D defines as a dict of strings).");
    m.def("load_dict", &py_load_dict, py::arg("scene"), py::arg("allow_unused") = false,
          py::arg("search_dirs") = std::vector<std::string>{},
          py::arg("approximate_unsupported") = false,
          py::arg("plugin_path") = std::vector<std::string>{},
          "Build a scene from Python values, as Mitsuba 3's load_dict: {'type': 'scene', "
          "key: object...}, each object a dict with a 'type' (a top-level key is its id), "
          "parameters as bool, int, float, str, 3-vectors (points), 4x4 matrices (row-major "
          "to_world), {'type': 'rgb', 'value': [r, g, b]}, {'type': 'spectrum', 'value': ...}, "
          "{'type': 'ref', 'id': ...} or nested objects. A mesh in memory is {'type': 'mesh', "
          "'vertex_positions': (n, 3), 'faces': (m, 3), optional 'vertex_normals': (n, 3) and "
          "'vertex_texcoords': (n, 2) with v down the image, as Mitsuba's}.");
    m.def("dict_to_xml", &py_dict_to_xml, py::arg("scene"), py::arg("path"),
          py::arg("allow_unused") = false, py::arg("search_dirs") = std::vector<std::string>{},
          py::arg("plugin_path") = std::vector<std::string>{},
          "Write a load_dict scene as Mitsuba 3 XML, its meshes as binary PLY files in "
          "PATHSTEM-meshes/ beside it. The scene is loaded first (a scene gilab refuses is not "
          "written); files appear whole or not at all.");
    m.def("xml_to_dict", &py_xml_to_dict, py::arg("path"),
          py::arg("defines") = std::map<std::string, std::string>{},
          py::arg("search_dirs") = std::vector<std::string>{}, py::arg("meshes") = true,
          "A scene file as load_dict's dict (for importers): includes merged, 0.x upgraded, "
          "defaults substituted; colours as {'type': 'rgb'}, transforms as 4x4 arrays; with "
          "meshes, ply, obj and serialized shapes as {'type': 'mesh'} of their geometry (uv "
          "in Mitsuba's convention). Unnamed objects are keyed TAG_N.");
    m.def("render", &py_render, py::arg("scene"), py::arg("integrator") = py::none(),
          py::arg("spp") = py::none(), py::arg("time") = py::none(), py::arg("threads") = 0,
          py::arg("seed") = py::none(), py::arg("plugin_path") = std::vector<std::string>{},
          py::arg("progress") = py::none(), py::arg("progress_interval") = 1.0,
          py::arg("variance") = true,
          "Render a scene. integrator: 'type[:k=v,...]' (the scene's own by default); time: a "
          "budget in seconds instead of spp. progress(done, total, image): called on this thread "
          "after passes (total 0 under a time budget; image, the render so far, at most every "
          "progress_interval seconds, else None); it cancels the render by returning True. "
          "variance=False leaves result['variance'] empty and renders in the passes `gilab "
          "render` takes without --variance, so that the image is that command's to the bit. "
          "Returns a dict: image and variance (float32 arrays of shape (height, width, 3)) and "
          "stats (stats['cancelled'] tells a cancelled render). Ctrl-C cancels it.");
    py::class_<PySession>(m, "Session",
                          "An integrator instance kept across the frames of an animation")
        .def(py::init<const std::optional<std::string>&, std::optional<int>, std::optional<double>,
                      int, std::optional<uint64_t>, bool, std::vector<std::string>, bool>(),
             py::arg("integrator") = py::none(), py::arg("spp") = py::none(),
             py::arg("time") = py::none(), py::arg("threads") = 0, py::arg("seed") = py::none(),
             py::arg("variance") = true, py::arg("plugin_path") = std::vector<std::string>{},
             py::arg("allow_unused") = false,
             "The options of gilab.render, for every frame (allow_unused: integrator "
             "parameters the plugin does not have are warned of instead of refused).")
        .def("render", &PySession::render, py::arg("scene"), py::arg("progress") = py::none(),
             py::arg("progress_interval") = 1.0,
             "Render the next frame. Where it differs from the frame before in its emitters "
             "alone, the instance is told what moved and keeps its state (incremental IR "
             "updates its VPLs); stats['kept_instance'] says whether it did.");
    m.def("metrics", &py_metrics, py::arg("image"), py::arg("reference"),
          py::arg("reference_variance") = py::none(),
          "gilab compare's metrics: rel_mse (eps 1e-2), rmse, bias, ssim, z_fail (with the "
          "reference's variance), nonfinite.");
    m.def("plugins", &py_plugins, py::arg("plugin_path") = std::vector<std::string>{},
          "The integrator plugins found, with their parameter schemas.");
    m.def(
        "read_image", [](const std::string& path) { return to_array(read_image(path)); },
        py::arg("path"), "Read an image (EXR, PNG...) as float32 (height, width, 3).");
    m.def(
        "write_exr",
        [](const std::string& path, const py::handle& image, bool half) {
            ExrOptions o;
            o.half = half;
            write_exr(path, from_array(image, "image"), o);
        },
        py::arg("path"), py::arg("image"), py::arg("half") = false, "Write scene-linear EXR.");
    m.def(
        "write_display",
        [](const std::string& path, const py::handle& image, const std::string& config,
           const std::string& display, const std::string& view, float exposure) {
            write_display(path, from_array(image, "image"), {config, display, view, exposure});
        },
        py::arg("path"), py::arg("image"), py::arg("config") = "", py::arg("display") = "",
        py::arg("view") = "", py::arg("exposure") = 0.f,
        "Write a display image (PNG, JPEG) through OpenColorIO, as `gilab render` does.");
    m.def(
        "_live_instances",
        [] {
            LiveCounts c = live_counts();
            py::dict d;
            d["sessions"] = c.sessions;
            d["instances"] = c.instances;
            return d;
        },
        "Render sessions and integrator instances alive (for tests).");
}
