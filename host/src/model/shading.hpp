// BSDFs and emitters of the host: what gl_host_api's bsdf_* and emitter_* entries compute.
#pragma once

#include "model/scene.hpp"

#include <gilab/gilab_api.h>

namespace gilab {

// BSDF of a hit (the default diffuse when the shape has none).
Color bsdf_eval(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode);
bool bsdf_sample(const Scene& sc, const gl_hit& h, Vec3 wo, float u_lobe, Vec2 u, int mode,
                 gl_bsdf_sample& out);
float bsdf_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi);
// bsdf_eval, with pdf = bsdf_pdf(wo, wi) and *pdf_rev = bsdf_pdf(wi, wo) (when not null).
Color bsdf_eval_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode, float& pdf,
                    float* pdf_rev);
Color bsdf_albedo(const Scene& sc, const gl_hit& h);
bool bsdf_is_diffuse(const Scene& sc, int32_t bsdf);
// What passes straight through the hit's surface (BsdfNode::null_transmission).
Color bsdf_null_transmission(const Scene& sc, const gl_hit& h, Vec3 wo);
// The relative IOR the pair crosses: the IOR on wi's side over wo's (gl_host_api::bsdf_eta).
float bsdf_eta(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi);
// gl_bsdf_flags of every lobe of the hit's BSDF.
uint32_t bsdf_flags(const Scene& sc, const gl_hit& h);
// An upper bound on the largest channel of bsdf_eval(wo, wi) over wi within acos(cos_beta) of
// `axis` (world); negative when the hit's BSDF gives none.
float bsdf_bound(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 axis, float cos_beta);

bool emitter_sample_direct(const Scene& sc, const gl_point& ref, float u_pick, Vec2 u,
                           gl_emitter_sample& out);
float emitter_pdf_direct(const Scene& sc, int32_t emitter, const gl_point& ref, const gl_point& at);
Color emitter_eval(const Scene& sc, int32_t emitter, const gl_hit& at, Vec3 w);
Color environment_eval(const Scene& sc, Vec3 dir, int32_t* emitter);
bool emitter_sample_ray(const Scene& sc, float u_pick, Vec2 u_pos, Vec2 u_dir, gl_emitter_ray& out);
void emitter_pdf_ray(const Scene& sc, int32_t emitter, const gl_point& at, Vec3 dir, float& pdf_pos,
                     float& pdf_dir);
uint32_t emitter_flags(const Emitter& e);
float spot_falloff(const Emitter& e, float cos_theta);
// Radiant intensity of a point-like emitter (point, spot, projector) in world direction d.
Color delta_intensity(const Emitter& e, Vec3 d);

// Uniform point on an emitting shape (area measure pdf = 1 / area).
gl_point sample_shape_point(const Shape& s, Vec2 u, float u_tri, Vec2* uv_out);
// Area-uniform in the world on an instance (exact for any invertible affine map).
gl_point sample_instance_point(const Scene& sc, const Shape& inst, Vec2 u, float u_tri);

} // namespace gilab
