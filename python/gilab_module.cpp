// gilab's Python module: load a scene, render it with any integrator, measure images with
// the metrics of `gilab compare`, write them with the executable's colour management. Built
// on the same host library as the executable, so that a render equals `gilab render`'s for the
// same scene, integrator, spp and seed.
#include "compare/metrics.hpp"
#include "io/image_io.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"
#include "util/error.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>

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
    std::string path;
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

// Renders on a worker thread while this one, holding the GIL only to look, watches for
// Python's signals: Ctrl-C (KeyboardInterrupt) cancels the render, which ends within a tile.
py::dict py_render(const PyScene& ps, const std::optional<std::string>& integrator,
                   std::optional<int> spp, std::optional<double> time, int threads,
                   std::optional<uint64_t> seed, const std::vector<std::string>& plugin_path) {
    std::shared_ptr<const Scene> scene = ps.scene;
    if (integrator || spp || seed) { // the executable's --integrator, --spp, --seed
        LoadOptions o = ps.options;
        if (integrator) o.integrator = *integrator;
        if (spp) o.spp = *spp;
        if (seed) o.seed = *seed;
        scene = std::make_shared<Scene>(load_scene(ps.path, o));
    }
    registry().find_or_load(scene->integrator.type, plugin_dirs(plugin_path));
    std::atomic<bool> cancel{false};
    RenderOptions ro;
    ro.threads = threads;
    ro.allow_unused = ps.options.allow_unused;
    ro.cancel = &cancel;
    ro.time_budget = time.value_or(0.0);
    std::future<RenderResult> job =
        std::async(std::launch::async, [&] { return gilab::render(*scene, registry(), ro); });
    bool interrupted = false;
    {
        py::gil_scoped_release unlocked;
        while (job.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
            py::gil_scoped_acquire locked;
            if (PyErr_CheckSignals() != 0) {
                interrupted = true;
                cancel = true;
                break;
            }
        }
        job.wait();
    }
    RenderResult r = job.get(); // rethrows the render's error, after the worker has finished
    if (interrupted) throw py::error_already_set();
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
    for (const auto& [k, v] : r.stats)
        stats[py::str(k)] = v;
    py::dict out;
    out["image"] = to_array(r.image);
    out["variance"] = to_array(r.variance);
    out["stats"] = stats;
    return out;
}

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
    m.def("render", &py_render, py::arg("scene"), py::arg("integrator") = py::none(),
          py::arg("spp") = py::none(), py::arg("time") = py::none(), py::arg("threads") = 0,
          py::arg("seed") = py::none(), py::arg("plugin_path") = std::vector<std::string>{},
          "Render a scene. integrator: 'type[:k=v,...]' (the scene's own by default); time: a "
          "budget in seconds instead of spp. Returns a dict: image and variance (float32 "
          "arrays of shape (height, width, 3)) and stats. Ctrl-C cancels it.");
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
