// Accel's lanes forms: rays read from and hit records written to structure-of-arrays lanes
// directly. Building gl_ray and gl_hit in between, field by field, was 10-17 % of a path render
// over lanes on peer-cbox, more than the shading it feeds; without them the render took 8-9 %
// less time. (A loop over the lanes vectorized with gathers from the records ran no faster
// than the plain loop over the hits here.)
#include "model/geometry.hpp"
#include "render/accel_impl.hpp"

#include <gilab/lanes.hpp>

namespace gilab {

uint32_t Accel::intersect_lanes(gl_lanes& l, bool coherent) const {
    const uint32_t n = l.n;
    uint32_t lane[GL_LANES], m = 0;
    for (uint32_t i = 0; i < n; ++i) {
        l.found[i] = 0;
        l.bsdf[i] = -1; // what the kernels read for a lane without a hit
        lane[m] = i;
        m += l.active[i] != 0 ? 1 : 0;
    }
    alignas(64) RTCRayHit rh[GL_LANES];
    for (uint32_t k = 0; k < m; ++k) {
        uint32_t i = lane[k];
        RTCRay& r = rh[k].ray;
        r.org_x = l.ox[i], r.org_y = l.oy[i], r.org_z = l.oz[i];
        r.dir_x = l.dx[i], r.dir_y = l.dy[i], r.dir_z = l.dz[i];
        r.tnear = l.tmin[i], r.tfar = l.tmax[i];
        r.time = 0.f, r.mask = 0xFFFFFFFFu, r.id = 0, r.flags = 0;
        rh[k].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh[k].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    impl_->trace(rh, m, coherent);

    // The hits on the scene's own meshes, whose records are asked for first (their misses
    // overlap) and built next; then the few others (spheres, instances) through fill_hit.
    const TriangleRecord* table = impl_->triangles.data();
    alignas(64) uint32_t rid[GL_LANES];
    alignas(64) float b1[GL_LANES], b2[GL_LANES];
    uint32_t tri[GL_LANES], n_tri = 0, other[GL_LANES], n_other = 0, shaded[GL_LANES], n_shaded = 0;
    const Impl::GeomLanes* geoms = impl_->geom_lanes.data();
    for (uint32_t k = 0; k < m; ++k) {
        const RTCHit& h = rh[k].hit;
        if (h.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        uint32_t i = lane[k];
        l.found[i] = 1;
        // (an instance's hit names its member by geomID within the group: not in the table)
        bool own_mesh = h.instID[0] == RTC_INVALID_GEOMETRY_ID && geoms[h.geomID].own_mesh;
        if (!own_mesh) {
            other[n_other++] = k;
            continue;
        }
        const Impl::GeomLanes& g = geoms[h.geomID];
        tri[n_tri++] = i;
        rid[i] = g.first_triangle + h.primID;
        __builtin_prefetch(table + rid[i]);
        b1[i] = h.u, b2[i] = h.v;
        l.t[i] = rh[k].ray.tfar;
        l.shape[i] = g.shape, l.prim[i] = h.primID;
        l.bsdf[i] = g.bsdf, l.emitter[i] = g.emitter;
        shaded[n_shaded] = i;
        n_shaded += g.shaded;
    }
    for (uint32_t j = 0; j < n_tri; ++j) {
        uint32_t i = tri[j];
        gl_point pt = triangle_point(table[rid[i]], b1[i], b2[i]);
        l.px[i] = pt.p.x, l.py[i] = pt.p.y, l.pz[i] = pt.p.z;
        l.ex[i] = pt.p_error.x, l.ey[i] = pt.p_error.y, l.ez[i] = pt.p_error.z;
        // fill_local's normals and (u, v) before the mesh's own
        l.ngx[i] = l.nsx[i] = pt.n.x, l.ngy[i] = l.nsy[i] = pt.n.y, l.ngz[i] = l.nsz[i] = pt.n.z;
        l.u[i] = b1[i], l.v[i] = b2[i];
    }
    for (uint32_t j = 0; j < n_other; ++j) {
        uint32_t k = other[j], i = lane[k];
        const RTCHit& h = rh[k].hit;
        gl_ray ray{{l.ox[i], l.oy[i], l.oz[i]}, {l.dx[i], l.dy[i], l.dz[i]}, l.tmin[i], l.tmax[i]};
        gl_hit hit;
        fill_hit(impl_->shape_of(scene_, h), h.primID, h.u, h.v, ray, rh[k].ray.tfar, embree_ng(h),
                 hit);
        put_lane_hit(l, i, hit);
    }
    for (uint32_t k = 0; k < n_shaded; ++k) {
        uint32_t i = shaded[k];
        gl_vec3 ns{l.nsx[i], l.nsy[i], l.nsz[i]};
        triangle_shading(scene_.shapes[l.shape[i]], table[rid[i]], b1[i], b2[i], ns, l.u[i],
                         l.v[i]);
        l.nsx[i] = ns.x, l.nsy[i] = ns.y, l.nsz[i] = ns.z;
    }
    return m;
}

uint32_t Accel::occluded_lanes(const SegmentLanes& s, const int32_t* active, uint32_t n,
                               int32_t* occluded) const {
    uint32_t lane[GL_LANES], m = 0;
    for (uint32_t i = 0; i < n; ++i) {
        occluded[i] = 0;
        lane[m] = i;
        m += active[i] != 0 ? 1 : 0;
    }
    alignas(64) RTCRay r[GL_LANES];
    for (uint32_t k = 0; k < m; ++k) {
        uint32_t i = lane[k];
        r[k].org_x = s.ox[i], r[k].org_y = s.oy[i], r[k].org_z = s.oz[i];
        r[k].dir_x = s.dx[i], r[k].dir_y = s.dy[i], r[k].dir_z = s.dz[i];
        r[k].tnear = 0.f, r[k].tfar = kSegmentEnd;
        r[k].time = 0.f, r[k].mask = 0xFFFFFFFFu, r[k].id = 0, r[k].flags = 0;
    }
    impl_->occlude(r, m);
    for (uint32_t k = 0; k < m; ++k)
        occluded[lane[k]] = r[k].tfar < 0.f ? 1 : 0;
    return m;
}

} // namespace gilab
