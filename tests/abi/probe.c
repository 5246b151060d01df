/* Every type of the plugin interface, reachable from one exported function, so that abidw
 * records their layouts (members, offsets, sizes, signatures of the function pointers, enum
 * values) from this library's debug information. check-abi.sh compares them with the
 * committed baseline. */
#include <gilab/gilab_api.h>

__attribute__((visibility("default"))) void
gilab_abi_probe(gl_host_api* host, gl_integrator_desc* desc, gl_registry* registry, gl_hit* hit,
                gl_point* point, gl_ray* ray, gl_emitter_sample* emitter_sample,
                gl_emitter_ray* emitter_ray, gl_bsdf_sample* bsdf_sample,
                gl_sensor_sample* sensor_sample, gl_tile* tile, gl_sampler* sampler,
                gl_param_def* param_def, gl_param_value* param_value, gl_param_set* param_set,
                gl_error_sink* error_sink, gl_scene_change* scene_change,
                gl_plugin_api_version_fn version_fn, gl_plugin_register_fn register_fn,
                enum gl_emitter_flags emitter_flags, enum gl_transport_mode mode,
                enum gl_bsdf_flags bsdf_flags, enum gl_sensor_flags sensor_flags,
                enum gl_log_level level, enum gl_param_type param_type, enum gl_status status) {
    (void)host, (void)desc, (void)registry, (void)hit, (void)point, (void)ray;
    (void)emitter_sample, (void)emitter_ray, (void)bsdf_sample, (void)sensor_sample, (void)tile;
    (void)sampler, (void)param_def, (void)param_value, (void)param_set, (void)error_sink;
    (void)scene_change, (void)version_fn, (void)register_fn, (void)emitter_flags, (void)mode;
    (void)bsdf_flags, (void)sensor_flags, (void)level, (void)param_type, (void)status;
}
