// How evenly VPLs cover the light's projection (incremental instant radiosity, Laine et al.
// 2007, seed section 3.2): the Delaunay triangulation of their projected positions, kept up to
// date as VPLs come and go. Removal takes the VPL where coverage is densest (an end of the
// shortest Delaunay edge); insertion goes where it is thinnest (the Voronoi vertex, inside the
// unit disk, farthest from its nearest VPLs). Distances are measured in the projection.
#pragma once

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

namespace gilab::iir {

class Coverage {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
    using Tds = CGAL::Triangulation_data_structure_2<Vb>;
    using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;

  public:
    struct Point {
        double x, y;
    };
    struct Hole {
        Point centre;
        double radius; // distance to the nearest VPL
    };

    // Adds a projected VPL under the caller's id; false (nothing added) when a VPL is already
    // at exactly that point.
    bool insert(int id, Point p) {
        Dt::Vertex_handle v = dt_.insert(Dt::Point(p.x, p.y));
        auto known = handles_.find(v->info());
        if (known != handles_.end() && known->second == v) return false;
        v->info() = id;
        handles_[id] = v;
        return true;
    }

    void remove(int id) {
        auto it = handles_.find(id);
        if (it == handles_.end()) return;
        dt_.remove(it->second);
        handles_.erase(it);
    }

    size_t size() const { return handles_.size(); }

    // The id to remove where VPLs are densest: of the shortest Delaunay edge's two ends, the
    // one whose other nearest neighbour is nearer. nullopt with fewer than two VPLs.
    std::optional<int> densest() const {
        if (handles_.size() < 2) return std::nullopt;
        double best = std::numeric_limits<double>::infinity();
        Dt::Vertex_handle a, b;
        for (auto e = dt_.finite_edges_begin(); e != dt_.finite_edges_end(); ++e) {
            Dt::Vertex_handle u = e->first->vertex(Dt::cw(e->second)),
                              w = e->first->vertex(Dt::ccw(e->second));
            double d = CGAL::squared_distance(u->point(), w->point());
            if (d < best) {
                best = d;
                a = u;
                b = w;
            }
        }
        if (a == Dt::Vertex_handle()) return handles_.begin()->first; // all collinear: any
        return second_nearest(a, b) <= second_nearest(b, a) ? a->info() : b->info();
    }

    // The largest empty circle centred inside the unit disk: the Voronoi vertex (a Delaunay
    // triangle's circumcentre) farthest from its nearest VPLs. With fewer than three VPLs in
    // general position, the farthest of a fixed set of candidates in the disk.
    std::optional<Hole> thinnest() const {
        std::optional<Hole> best;
        auto consider = [&](Point c) {
            if (c.x * c.x + c.y * c.y >= 1.0) return;
            double r = nearest_distance(c);
            if (!best || r > best->radius) best = Hole{c, r};
        };
        for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
            Dt::Point c = dt_.circumcenter(f);
            consider({CGAL::to_double(c.x()), CGAL::to_double(c.y())});
        }
        if (!best || dt_.dimension() < 2) {
            consider({0, 0});
            for (int k = 0; k < 32; ++k)
                for (double r : {0.5, 0.95})
                    consider({r * std::cos(k * 0.19634954), r * std::sin(k * 0.19634954)});
        }
        return best;
    }

    // Each VPL's share of the projection: a third of the area of its Delaunay triangles (the
    // barycentric dual cell), normalized to sum to 1. Even coverage gives 1/N each; a VPL in a
    // cluster gets less, one beside a hole more.
    std::map<int, double> shares() const {
        std::map<int, double> area;
        double total = 0;
        for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
            double a = std::abs(CGAL::to_double(
                CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point())));
            for (int k = 0; k < 3; ++k)
                area[f->vertex(k)->info()] += a / 3;
            total += a;
        }
        std::map<int, double> out;
        for (const auto& [id, v] : handles_)
            out[id] = total > 0 ? area[id] / total : 1.0 / double(handles_.size());
        return out;
    }

    // Coverage uniformity: the coefficient of variation (std / mean) of every VPL's distance
    // to its nearest neighbour; 0 for a perfect lattice.
    double nearest_neighbour_spread() const {
        std::vector<double> d;
        for (const auto& [id, v] : handles_) {
            double m = std::numeric_limits<double>::infinity();
            auto c = dt_.incident_vertices(v), done = c;
            if (c != nullptr) do {
                    if (!dt_.is_infinite(c))
                        m = std::min(m, std::sqrt(CGAL::squared_distance(v->point(), c->point())));
                } while (++c != done);
            if (std::isfinite(m)) d.push_back(m);
        }
        if (d.size() < 2) return 0;
        double mean = 0, var = 0;
        for (double x : d)
            mean += x;
        mean /= double(d.size());
        for (double x : d)
            var += (x - mean) * (x - mean);
        return std::sqrt(var / double(d.size() - 1)) / mean;
    }

    // Distance from p to its nearest VPL (2, the disk's diameter, when there is none).
    double nearest_distance(Point p) const {
        Dt::Vertex_handle v = dt_.nearest_vertex(Dt::Point(p.x, p.y));
        if (v == Dt::Vertex_handle()) return 2.0;
        return std::sqrt(CGAL::squared_distance(v->point(), Dt::Point(p.x, p.y)));
    }

  private:
    // v's distance to its nearest Delaunay neighbour other than `except`.
    double second_nearest(Dt::Vertex_handle v, Dt::Vertex_handle except) const {
        double m = std::numeric_limits<double>::infinity();
        auto c = dt_.incident_vertices(v), done = c;
        if (c != nullptr) do {
                if (!dt_.is_infinite(c) && Dt::Vertex_handle(c) != except)
                    m = std::min(m, CGAL::squared_distance(v->point(), c->point()));
            } while (++c != done);
        return m;
    }

    Dt dt_;
    std::map<int, Dt::Vertex_handle> handles_;
};

} // namespace gilab::iir
