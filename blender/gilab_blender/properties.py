"""The Render properties of the gilab engine, built from the plugins' own schemas
(gilab.plugins()): every integrator and each of its parameters with its range and its doc."""
import bpy

# one PropertyGroup class per integrator, made at registration from its schema
_param_classes = []
_schemas = {}


def _parse(kind, text):
    try:
        if kind == "bool":
            return text.strip().lower() in {"true", "1"}
        if kind == "int":
            return int(float(text))
        if kind == "float":
            return float(text)
    except ValueError:
        return {"int": 0, "float": 0.0}.get(kind, False)
    return text


def _prop(p):
    name, kind, doc = p["name"], p["type"], p["doc"]
    default = _parse(kind, p["default"])
    lo, hi = p["min"], p["max"]
    if kind == "bool":
        return bpy.props.BoolProperty(name=name, description=doc, default=default)
    if kind == "int":
        kw = {}
        if lo > -2**31:
            kw["min"] = int(max(lo, -2**31))
        if hi < 2**31 - 1:
            kw["max"] = int(min(hi, 2**31 - 1))
        default = int(min(max(default, kw.get("min", default)), kw.get("max", default)))
        return bpy.props.IntProperty(name=name, description=doc, default=default, **kw)
    if kind == "float":
        kw = {}
        if lo > -3.0e38:
            kw["min"] = float(lo)
        if hi < 3.0e38:
            kw["max"] = float(hi)
        return bpy.props.FloatProperty(name=name, description=doc, default=default, **kw)
    return bpy.props.StringProperty(name=name, description=doc, default=p["default"])


def changed_parameters(settings):
    """The chosen integrator's parameters that differ from the plugin's defaults, typed."""
    schema = _schemas.get(settings.integrator)
    if schema is None:
        return {}
    group = getattr(settings, "params_" + settings.integrator)
    changed = {}
    for p in schema["parameters"]:
        v = getattr(group, p["name"])
        default = _parse(p["type"], p["default"])
        if p["type"] == "float":
            if abs(v - default) > 1e-6 * max(1.0, abs(default)):
                changed[p["name"]] = float(v)
        elif v != default:
            changed[p["name"]] = {"bool": bool, "int": int}.get(p["type"], str)(v)
    return changed


def integrator_dict(settings):
    """The chosen integrator as a load_dict object: its type and the parameters changed."""
    return dict({"type": settings.integrator}, **changed_parameters(settings))


class GilabSettings(bpy.types.PropertyGroup):
    pass  # annotations are added in register(), once the plugins are known


def register(plugins):
    """Registers the settings; `plugins` is gilab.plugins(), or [] when gilab was not found."""
    _schemas.clear()
    for p in plugins:
        _schemas[p["name"]] = p
    ann = {
        "integrator": bpy.props.EnumProperty(
            name="Integrator", description="The light-transport algorithm (a gilab plugin)",
            items=[(n, n, _schemas[n]["doc"][:200]) for n in sorted(_schemas)] or
            [("path", "path", "")],
            default="path" if "path" in _schemas or not _schemas else sorted(_schemas)[0]),
        "spp": bpy.props.IntProperty(name="Samples", description="Samples per pixel",
                                     default=16, min=1, max=1 << 24),
        "time_budget": bpy.props.FloatProperty(
            name="Time budget", description="Seconds to render passes for, instead of a sample "
            "count (0: render the samples)", default=0.0, min=0.0, unit="TIME_ABSOLUTE"),
        "rfilter": bpy.props.EnumProperty(
            name="Pixel filter", description="The film's reconstruction filter (Mitsuba's "
            "rfilter, at its default width)", default="gaussian",
            items=[("gaussian", "Gaussian", "Mitsuba's default: standard deviation 0.5 pixel"),
                   ("box", "Box", "one pixel"), ("tent", "Tent", "radius 1 pixel")]),
        "threads": bpy.props.IntProperty(name="Threads", description="0: every core",
                                         default=0, min=0, max=1024),
        "seed": bpy.props.IntProperty(name="Seed", description="The sampler's seed",
                                      default=0, min=0),
        "update_interval": bpy.props.FloatProperty(
            name="Image updates", description="Seconds between updates of the image on screen",
            default=1.0, min=0.1, max=60.0),
        # Compare integrators (gilab compare)
        "compare_configurations": bpy.props.StringProperty(
            name="Configurations", default="path; bdpt; clamped_ir",
            description="Integrator configurations separated by ';', each TYPE[:name=v1,v2,...]"
            "[@SECONDS,...] as gilab compare takes them"),
        "compare_time_budgets": bpy.props.StringProperty(
            name="Time budgets", default="1,2,4",
            description="Seconds each configuration renders for (empty: the samples above)"),
        "compare_reference_integrator": bpy.props.StringProperty(
            name="Reference", default="bdpt", description="Integrator of the reference render"),
        "compare_reference_time": bpy.props.FloatProperty(
            name="Reference time", default=60.0, min=0.1, unit="TIME_ABSOLUTE",
            description="Seconds the reference renders for"),
        "compare_output": bpy.props.StringProperty(
            name="Report folder", default="//gilab-compare", subtype="DIR_PATH",
            description="Where the report goes (the scene is exported into its scene/ folder)"),
    }
    for name, schema in sorted(_schemas.items()):
        cls = type("GilabParams_" + name, (bpy.types.PropertyGroup,),
                   {"__annotations__": {p["name"]: _prop(p) for p in schema["parameters"]}})
        bpy.utils.register_class(cls)
        _param_classes.append(cls)
        ann["params_" + name] = bpy.props.PointerProperty(type=cls)
    GilabSettings.__annotations__ = ann
    bpy.utils.register_class(GilabSettings)
    bpy.types.Scene.gilab = bpy.props.PointerProperty(type=GilabSettings)


def unregister():
    del bpy.types.Scene.gilab
    bpy.utils.unregister_class(GilabSettings)
    for cls in reversed(_param_classes):
        bpy.utils.unregister_class(cls)
    _param_classes.clear()


class GILAB_PT_render(bpy.types.Panel):
    bl_label = "gilab"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"GILAB"}

    @classmethod
    def poll(cls, context):
        return context.engine == "GILAB"

    def draw(self, context):
        from . import engine
        layout = self.layout
        layout.use_property_split = True
        if engine.missing_reason:
            for line in engine.missing_reason.split(". "):
                layout.label(text=line, icon="ERROR")
            return
        s = context.scene.gilab
        layout.prop(s, "integrator")
        schema = _schemas.get(s.integrator)
        if schema:
            box = layout.box()
            box.label(text=schema["doc"][:120])
            group = getattr(s, "params_" + s.integrator)
            for p in schema["parameters"]:
                box.prop(group, p["name"])
        layout.prop(s, "spp")
        layout.prop(s, "time_budget")
        layout.prop(s, "threads")
        layout.prop(s, "seed")
        layout.prop(s, "rfilter")
        layout.prop(s, "update_interval")
        box = layout.box()
        box.label(text="Compare integrators (gilab compare)")
        for name in ("compare_configurations", "compare_time_budgets",
                     "compare_reference_integrator", "compare_reference_time", "compare_output"):
            box.prop(s, name)
        box.operator("gilab.compare_integrators")
