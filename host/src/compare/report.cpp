#include "compare/report.hpp"

#include "util/error.hpp"
#include "util/markup.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string g3(double v) { return fmt("%.3g", v); }

void write_text_atomic(const fs::path& path, const std::string& text) {
    fs::path tmp = path;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out.flush()) throw Error("cannot write '" + tmp.string() + "'");
    }
    fs::rename(tmp, path);
}

std::string html_escape(const std::string& s) { return markup_escaped(s); }

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string o = "\"";
    for (char c : s)
        o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string csv(const CompareReport& r) {
    std::ostringstream o;
    o << "id,family,integrator,label,time_budget_s,status,failure,spp,rays,render_s_median,"
         "render_s_min,render_s_max,wall_s_median,cpu_s_median,peak_rss_mib,rmse,rel_mse,bias,"
         "ssim,z_fail,nonfinite,rank,host\n";
    for (const CompareRow& x : r.rows) {
        o << x.id << ',' << x.family << ',' << csv_field(x.spec) << ',' << csv_field(x.label) << ','
          << x.time_budget << ',' << (x.ok ? "ok" : "failed") << ',' << csv_field(x.failure) << ',';
        if (x.ok)
            o << x.spp << ',' << x.rays << ',' << x.render_seconds.median << ','
              << x.render_seconds.min << ',' << x.render_seconds.max << ',' << x.wall_seconds.median
              << ',' << x.cpu_seconds.median << ',' << x.peak_rss_mib << ',' << x.error.rmse << ','
              << x.error.rel_mse << ',' << x.error.bias << ',' << x.error.ssim << ','
              << x.error.z_fail << ',' << x.error.nonfinite;
        else
            o << ",,,,,,,,,,,,,";
        o << ',' << x.rank << ',' << csv_field(x.host) << '\n';
    }
    return o.str();
}

nlohmann::json spread_json(const Spread& s) {
    return {{"median", s.median}, {"min", s.min}, {"max", s.max}};
}

std::string json(const CompareReport& r) {
    nlohmann::json j;
    j["scene"] = r.scene;
    j["command"] = r.command;
    j["interrupted"] = r.interrupted;
    j["reference"] = {{"source", r.reference.source},
                      {"path", r.reference.path},
                      {"integrator", r.reference.integrator},
                      {"seconds", r.reference.seconds},
                      {"spp", r.reference.spp},
                      {"seed", r.reference.seed},
                      {"has_variance", r.reference.has_variance}};
    j["results"] = nlohmann::json::array();
    for (const CompareRow& x : r.rows) {
        nlohmann::json row = {{"id", x.id},
                              {"family", x.family},
                              {"integrator", x.spec},
                              {"label", x.label},
                              {"time_budget_s", x.time_budget},
                              {"status", x.ok ? "ok" : "failed"},
                              {"rank", x.rank},
                              {"host", x.host}};
        if (!x.ok) {
            row["failure"] = x.failure;
        } else {
            row["spp"] = x.spp;
            row["rays"] = x.rays;
            row["render_s"] = spread_json(x.render_seconds);
            row["wall_s"] = spread_json(x.wall_seconds);
            row["cpu_s"] = spread_json(x.cpu_seconds);
            row["peak_rss_mib"] = x.peak_rss_mib;
            row["error"] = {{"rmse", x.error.rmse},     {"rel_mse", x.error.rel_mse},
                            {"bias", x.error.bias},     {"ssim", x.error.ssim},
                            {"z_fail", x.error.z_fail}, {"nonfinite", x.error.nonfinite}};
            row["image"] = "images/" + x.id + ".png";
            row["error_image"] = "errors/" + x.id + ".png";
        }
        j["results"].push_back(row);
    }
    j["equal_error"] = {{"rel_mse", r.target_rel_mse}, {"summary", r.equal_error_summary}};
    j["equal_time"] = {{"seconds", r.equal_time}, {"summary", r.equal_time_summary}};
    return j.dump(2) + "\n";
}

// "rank 1 on node-a": where a row ran (rank 0 in a run without mpirun).
std::string ran_on(const CompareRow& x) {
    return "<td>rank " + std::to_string(x.rank) + " on " + html_escape(x.host) + "</td>";
}

std::string row_html(const CompareRow& x) {
    std::ostringstream o;
    o << "<tr><td>" << html_escape(x.label) << "</td>";
    if (!x.ok) {
        o << "<td colspan=\"10\" class=\"failed\">failed: " << html_escape(x.failure) << "</td>"
          << ran_on(x) << "</tr>\n";
        return o.str();
    }
    o << "<td>" << x.spp << "</td><td>" << fmt("%.3f", x.render_seconds.median) << " ("
      << fmt("%.3f", x.render_seconds.min) << "&#8211;" << fmt("%.3f", x.render_seconds.max)
      << ")</td><td>" << fmt("%.3f", x.cpu_seconds.median) << "</td><td>"
      << fmt("%.1f", double(x.rays) * 1e-6) << "</td><td>" << fmt("%.0f", x.peak_rss_mib)
      << "</td><td>" << g3(x.error.rmse) << "</td><td>" << g3(x.error.rel_mse) << "</td><td>"
      << fmt("%+.2f%%", 100 * x.error.bias) << "</td><td>" << fmt("%.3f", x.error.ssim)
      << "</td><td>" << (x.error.z_fail < 0 ? std::string("&#8211;") : g3(x.error.z_fail))
      << "</td>" << ran_on(x) << "</tr>\n";
    return o.str();
}

} // namespace

std::string format_seconds(double s) {
    return s < 10 ? fmt("%.2f s", s) : s < 100 ? fmt("%.1f s", s) : fmt("%.0f s", s);
}

void summarize(CompareReport& report, double target, double at) {
    std::map<std::string, std::vector<TradePoint>> points;
    std::vector<std::string> order;
    for (size_t i = 0; i < report.rows.size(); ++i) {
        const CompareRow& r = report.rows[i];
        if (!r.ok) continue;
        if (!points.count(r.family)) order.push_back(r.family);
        points[r.family].push_back({r.render_seconds.median, r.error.rel_mse, int(i)});
    }
    report.families.clear();
    for (const std::string& f : order)
        report.families.push_back({f, pareto_front(points[f])});
    report.equal_error_summary.clear();
    report.equal_time_summary.clear();
    if (report.families.empty()) return;
    report.target_rel_mse = target > 0 ? target : common_error_level(report.families);
    report.equal_time = at > 0 ? at : common_time(report.families);

    for (const TradeFamily& f : report.families) {
        std::optional<double> t = time_to_reach(f.front, report.target_rel_mse);
        const TradePoint& best = f.front.back();
        if (t && f.front.front().error < report.target_rel_mse)
            report.equal_error_summary.push_back(
                f.name + " is below relMSE " + g3(report.target_rel_mse) +
                " from its fastest result on (" + g3(f.front.front().error) + " in " +
                format_seconds(*t) + ")");
        else if (t)
            report.equal_error_summary.push_back(f.name + " reaches relMSE " +
                                                 g3(report.target_rel_mse) + " in " +
                                                 format_seconds(*t));
        else
            report.equal_error_summary.push_back(
                f.name + " does not reach relMSE " + g3(report.target_rel_mse) + " (best " +
                g3(best.error) + " in " + format_seconds(best.seconds) + ")");
        std::optional<double> e = error_within(f.front, report.equal_time);
        if (e)
            report.equal_time_summary.push_back("within " + format_seconds(report.equal_time) +
                                                " " + f.name + " reaches relMSE " + g3(*e));
        else
            report.equal_time_summary.push_back(f.name + " has no result within " +
                                                format_seconds(report.equal_time));
    }
}

std::string trade_plot_svg(const CompareReport& r) {
    const double W = 640, H = 420, L = 70, R = 150, T = 20, B = 50;
    double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
    for (const CompareRow& x : r.rows)
        if (x.ok && x.render_seconds.median > 0 && x.error.rel_mse > 0) {
            tmin = std::min(tmin, x.render_seconds.median);
            tmax = std::max(tmax, x.render_seconds.median);
            emin = std::min(emin, x.error.rel_mse);
            emax = std::max(emax, x.error.rel_mse);
        }
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
    if (tmax <= 0) {
        o << "<text x=\"" << W / 2 << "\" y=\"" << H / 2
          << "\" text-anchor=\"middle\">no successful configuration</text>\n</svg>\n";
        return o.str();
    }
    // whole decades around the data
    double x0 = std::floor(std::log10(tmin)), x1 = std::ceil(std::log10(tmax));
    double y0 = std::floor(std::log10(emin)), y1 = std::ceil(std::log10(emax));
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 <= y0) y1 = y0 + 1;
    auto px = [&](double t) { return L + (std::log10(t) - x0) / (x1 - x0) * (W - L - R); };
    auto py = [&](double e) { return H - B - (std::log10(e) - y0) / (y1 - y0) * (H - T - B); };
    o << "<g stroke=\"#ddd\">\n";
    for (double d = x0; d <= x1; ++d)
        o << "<line x1=\"" << px(std::pow(10, d)) << "\" y1=\"" << T << "\" x2=\""
          << px(std::pow(10, d)) << "\" y2=\"" << H - B << "\"/>\n";
    for (double d = y0; d <= y1; ++d)
        o << "<line x1=\"" << L << "\" y1=\"" << py(std::pow(10, d)) << "\" x2=\"" << W - R
          << "\" y2=\"" << py(std::pow(10, d)) << "\"/>\n";
    o << "</g>\n<g>\n";
    for (double d = x0; d <= x1; ++d)
        o << "<text x=\"" << px(std::pow(10, d)) << "\" y=\"" << H - B + 16
          << "\" text-anchor=\"middle\">" << g3(std::pow(10, d)) << "</text>\n";
    for (double d = y0; d <= y1; ++d)
        o << "<text x=\"" << L - 6 << "\" y=\"" << py(std::pow(10, d)) + 4
          << "\" text-anchor=\"end\">1e" << int(d) << "</text>\n";
    o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
      << "\" text-anchor=\"middle\">render time (s)</text>\n"
      << "<text transform=\"translate(16," << (T + H - B) / 2
      << ") rotate(-90)\" text-anchor=\"middle\">relative MSE</text>\n</g>\n";
    if (r.target_rel_mse > 0 && r.target_rel_mse >= std::pow(10, y0) &&
        r.target_rel_mse <= std::pow(10, y1))
        o << "<line class=\"equal-error\" x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\""
          << py(r.target_rel_mse) << "\" y2=\"" << py(r.target_rel_mse)
          << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n";
    for (size_t f = 0; f < r.families.size(); ++f) {
        const TradeFamily& fam = r.families[f];
        const char* colour = kColours[f % std::size(kColours)];
        o << "<g class=\"family\" stroke=\"" << colour << "\" fill=\"" << colour << "\">\n";
        o << "<polyline fill=\"none\" stroke-width=\"2\" points=\"";
        for (const TradePoint& p : fam.front)
            o << px(p.seconds) << "," << py(p.error) << " ";
        o << "\"/>\n";
        for (const CompareRow& x : r.rows)
            if (x.ok && x.family == fam.name && x.error.rel_mse > 0)
                o << "<circle cx=\"" << px(x.render_seconds.median) << "\" cy=\""
                  << py(x.error.rel_mse) << "\" r=\"4\"><title>" << html_escape(x.label) << ": "
                  << g3(x.error.rel_mse) << " in " << format_seconds(x.render_seconds.median)
                  << "</title></circle>\n";
        double ly = T + 16 + 20 * double(f);
        o << "<line x1=\"" << W - R + 14 << "\" x2=\"" << W - R + 36 << "\" y1=\"" << ly
          << "\" y2=\"" << ly << "\" stroke-width=\"2\"/>\n<text x=\"" << W - R + 42 << "\" y=\""
          << ly + 4 << "\" stroke=\"none\" fill=\"black\">" << html_escape(fam.name)
          << "</text>\n</g>\n";
    }
    o << "</svg>\n";
    return o.str();
}

void write_report(const std::string& dir, const CompareReport& r) {
    fs::path d(dir);
    write_text_atomic(d / "results.csv", csv(r));
    write_text_atomic(d / "results.json", json(r));
    std::string svg = trade_plot_svg(r);
    write_text_atomic(d / "plot.svg", svg);
    write_contact_sheet(dir, r);

    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
         "<meta charset=\"utf-8\"/>\n<title>gilab compare: "
      << html_escape(fs::path(r.scene).filename().string())
      << "</title>\n<style>\nbody{font-family:sans-serif;margin:2em;max-width:80em}\n"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;"
         "text-align:right}td:first-child{text-align:left}\n.failed{color:#b00;text-align:left}\n"
         "figure{display:inline-block;margin:4px;text-align:center;font-size:small}\n"
         "img{image-rendering:pixelated;width:192px}\n</style>\n</head>\n<body>\n<h1>gilab "
         "compare: "
      << html_escape(r.scene) << "</h1>\n<p><code>" << html_escape(r.command) << "</code></p>\n";
    if (r.interrupted) h << "<p class=\"failed\">Interrupted: the table is incomplete.</p>\n";
    h << "<p>Reference: " << html_escape(r.reference.integrator) << ", "
      << format_seconds(r.reference.seconds) << ", " << r.reference.spp << " spp ("
      << html_escape(r.reference.source) << ")</p>\n<h2>Trade</h2>\n<ul>\n";
    for (const std::string& s : r.equal_error_summary)
        h << "<li>" << html_escape(s) << "</li>\n";
    for (const std::string& s : r.equal_time_summary)
        h << "<li>" << html_escape(s) << "</li>\n";
    h << "</ul>\n"
      << svg
      << "<p>Each curve is a family's Pareto front: no other configuration of the family is both "
         "faster and more accurate. The dashed line is the equal-error level.</p>\n"
         "<h2>Results</h2>\n<table>\n<tr><th>configuration</th><th>spp</th><th>render s "
         "(min&#8211;max)</th><th>CPU s</th><th>Mrays</th><th>peak MiB</th><th>RMSE</th>"
         "<th>relMSE</th><th>bias</th><th>SSIM</th><th>z-fail</th><th>ran on</th></tr>\n";
    for (const CompareRow& x : r.rows)
        h << row_html(x);
    h << "</table>\n<h2>Images</h2>\n<p>Top: the display image; bottom: relative squared error, "
         "log<sub>10</sub> from 1e-4 (black) to 1 (yellow).</p>\n<div>\n<figure><img "
         "src=\"reference.png\" alt=\"reference\"/><figcaption>reference</figcaption></figure>\n";
    for (const CompareRow& x : r.rows)
        if (x.ok)
            h << "<figure><img src=\"images/" << x.id << ".png\" alt=\"" << html_escape(x.label)
              << "\"/><br/><img src=\"errors/" << x.id << ".png\" alt=\"error of "
              << html_escape(x.label) << "\"/><figcaption>" << html_escape(x.label)
              << "</figcaption></figure>\n";
    h << "</div>\n<p>All of it on one sheet: <a href=\"contact.png\">contact.png</a>; the "
         "numbers: <a href=\"results.csv\">results.csv</a>, <a "
         "href=\"results.json\">results.json</a>.</p>\n</body>\n</html>\n";
    write_text_atomic(d / "report.html", h.str());
}

} // namespace gilab
