#include "view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/mesh.hpp"
#include "tangent/constraints/rows.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::view {

extern const char kThreeVersion[];
extern const char kThreeJs[];
extern const std::size_t kThreeJsSize;
extern const char kOrbitControlsJs[];
extern const std::size_t kOrbitControlsJsSize;
extern const char kViewerJs[];
extern const std::size_t kViewerJsSize;
extern const char kPageHtml[];
extern const std::size_t kPageHtmlSize;
extern const char kThreeLicense[];
extern const std::size_t kThreeLicenseSize;

using namespace tangent::constraints;

namespace {

std::string base64(const void* data, std::size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < size) {
    unsigned v = p[i] << 16;
    if (i + 1 < size) v |= p[i + 1] << 8;
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += i + 1 < size ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// A small JSON writer: values in order, commas handled by a stack of "first element" flags.
// Numbers are written with 7 significant digits (the page draws in float32), non-finite ones as null.
class Json {
 public:
  Json& begin(char open) {
    comma();
    out_ << open;
    first_.push_back(true);
    return *this;
  }
  Json& end(char close) {
    out_ << close;
    first_.pop_back();
    return *this;
  }
  Json& key(const char* name) {
    comma();
    string(name);
    out_ << ':';
    pending_key_ = true;
    return *this;
  }
  Json& value(double v) {
    comma();
    if (!std::isfinite(v)) {
      out_ << "null";
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.7g", v);
      out_ << buf;
    }
    return *this;
  }
  Json& value(long long v) {
    comma();
    out_ << v;
    return *this;
  }
  Json& value(int v) { return value(static_cast<long long>(v)); }
  Json& value(std::size_t v) { return value(static_cast<long long>(v)); }
  Json& value(bool v) {
    comma();
    out_ << (v ? "true" : "false");
    return *this;
  }
  Json& value(const std::string& s) {
    comma();
    string(s);
    return *this;
  }
  Json& value(const char* s) { return value(std::string(s)); }
  Json& null() {
    comma();
    out_ << "null";
    return *this;
  }
  template <class V>
  Json& array(const V& values) {
    begin('[');
    for (const auto& v : values) value(v);
    return end(']');
  }
  Json& vec3(const Eigen::Vector3d& v) { return array(std::vector<double>{v.x(), v.y(), v.z()}); }
  // a 3x3 or 4x4 matrix, row-major
  template <class M>
  Json& matrix(const M& m) {
    begin('[');
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) value(static_cast<double>(m(r, c)));
    return end(']');
  }
  // float32 / uint32 arrays as base64 (little-endian, as the page's typed arrays read them)
  Json& floats(const std::vector<float>& v) { return value(base64(v.data(), v.size() * sizeof(float))); }
  Json& uints(const std::vector<std::uint32_t>& v) { return value(base64(v.data(), v.size() * sizeof(std::uint32_t))); }
  std::string str() const { return out_.str(); }

 private:
  void comma() {
    if (pending_key_) {
      pending_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ << ',';
      first_.back() = false;
    }
  }
  void string(const std::string& s) {
    out_ << '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '"' || c == '\\') {
        out_ << '\\' << ch;
      } else if (c == '<') {
        out_ << "\\u003c";  // never "</script>" inside the page's data block
      } else if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out_ << buf;
      } else {
        out_ << ch;
      }
    }
    out_ << '"';
  }
  std::ostringstream out_;
  std::vector<bool> first_;
  bool pending_key_ = false;
};

// distinct colours for ids: golden-angle hues
Eigen::Vector3d idColour(long long id) {
  const double h = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 6;
  const double s = 0.65, v = 0.95;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

void writeBox(Json& j, const std::string& name, long long id, const Eigen::Vector3d& center, const Eigen::Matrix3d& R,
              const Eigen::Vector3d& size, const std::string& method) {
  j.begin('{');
  j.key("name").value(name).key("id").value(id).key("method").value(method);
  j.key("center").vec3(center).key("R").matrix(R).key("size").vec3(size);
  j.end('}');
}

// constraint-set geometry drawn on every page that has it
void writeConstraints(Json& j, const ConstraintSet& set) {
  j.key("constraints").begin('{');
  j.key("margin").value(set.margin_m);
  j.key("workspace");
  if (set.workspace) {
    j.begin('{').key("min").vec3(set.workspace->min_m).key("max").vec3(set.workspace->max_m).end('}');
  } else {
    j.null();
  }
  j.key("planes").begin('[');
  for (const auto& p : set.planes)
    j.begin('{').key("name").value(p.name).key("normal").vec3(p.normal).key("offset").value(p.offset_m).end('}');
  j.end(']');
  j.key("boxes").begin('[');
  for (const auto& b : set.boxes)
    writeBox(j, b.name, b.id, b.center_m, b.R_base_box, b.size_m, b.source ? toString(b.source->method) : "given");
  j.end(']');
  j.end('}');
}

// vertex clustering on a grid: fewer triangles, the same outline to about a cell
TriangleMesh decimate(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return mesh;
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  double cell = bounds.diagonal().norm() / 200;
  TriangleMesh out;
  for (int attempt = 0; attempt < 8; ++attempt, cell *= 1.5) {
    std::unordered_map<long long, int> index;
    out = TriangleMesh{};
    std::vector<int> remap(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const Eigen::Vector3d g = ((mesh.vertices[v] - bounds.min()) / cell).array().floor();
      const long long key = (static_cast<long long>(g.x()) * 4096 + static_cast<long long>(g.y())) * 4096 +
                            static_cast<long long>(g.z());
      auto [it, added] = index.emplace(key, static_cast<int>(out.vertices.size()));
      if (added) out.vertices.push_back(mesh.vertices[v]);
      remap[v] = it->second;
    }
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3i r(remap[static_cast<std::size_t>(t.x())], remap[static_cast<std::size_t>(t.y())],
                              remap[static_cast<std::size_t>(t.z())]);
      if (r.x() != r.y() && r.y() != r.z() && r.x() != r.z()) out.triangles.push_back(r);
    }
    if (out.triangles.size() <= max_triangles) break;
  }
  return out;
}

// Every link with geometry or spheres: its mesh (link frame) and spheres; warnings for meshes that
// could not be read (the page still shows the spheres).
void writeLinks(Json& j, const RobotModel& model, const SphereCover& cover, const std::vector<LinkCoverStats>& stats,
                const PageLimits& limits, std::vector<int>* drawn, std::vector<std::string>* warnings) {
  j.key("links").begin('[');
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    const Link& link = model.links()[i];
    const LinkSpheres* spheres = cover.find(link.name);
    if (link.geometry.empty() && !spheres) continue;
    drawn->push_back(static_cast<int>(i));
    j.begin('{').key("name").value(link.name);
    std::vector<std::string> mesh_warnings;
    auto mesh = link.geometry.empty() ? Result<TriangleMesh>(TriangleMesh{}) : linkMesh(link, &mesh_warnings);
    for (auto& w : mesh_warnings) warnings->push_back(link.name + ": " + w);
    if (!mesh) warnings->push_back(link.name + ": " + mesh.errors().front().str());
    const TriangleMesh m = mesh ? decimate(*mesh, limits.link_triangles) : TriangleMesh{};
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;
    for (const auto& v : m.vertices)
      for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(v[c]));
    for (const auto& t : m.triangles)
      for (int c = 0; c < 3; ++c) indices.push_back(static_cast<std::uint32_t>(t[c]));
    j.key("positions").floats(positions).key("indices").uints(indices);
    j.key("spheres").begin('[');
    if (spheres)
      for (const auto& s : spheres->spheres)
        j.array(std::vector<double>{s.center_link_m.x(), s.center_link_m.y(), s.center_link_m.z(), s.radius_m});
    j.end(']');
    j.key("stats");
    auto st = std::find_if(stats.begin(), stats.end(), [&](const LinkCoverStats& s) { return s.link == link.name; });
    if (st != stats.end()) {
      j.begin('{').key("coverage").value(st->coverage).key("max_gap_m").value(st->max_gap_m);
      j.key("excess").value(st->excess_ratio()).key("triangles").value(st->triangles).end('}');
    } else {
      j.null();
    }
    j.end('}');
  }
  j.end(']');
}

std::string assemble(const std::string& title, const std::string& json) {
  const std::string tmpl(kPageHtml, kPageHtmlSize);
  // three.js as modules in data: URLs behind an import map: nothing is fetched when the page opens
  const std::string importmap = std::string("{\"imports\":{\"three\":\"data:text/javascript;base64,") +
                                base64(kThreeJs, kThreeJsSize) +
                                "\",\"three/addons/controls/OrbitControls.js\":\"data:text/javascript;base64," +
                                base64(kOrbitControlsJs, kOrbitControlsJsSize) + "\"}}";
  std::string title_html;
  for (char c : title) title_html += c == '<' ? std::string("&lt;") : c == '&' ? std::string("&amp;") : std::string(1, c);
  // the placeholders in the order the template has them, each searched after the previous
  // insertion, so that no inserted text (a scene name, the data) is ever taken for one
  const std::pair<const char*, std::string> parts[] = {
      {"@TITLE@", title_html}, {"@IMPORTMAP@", importmap}, {"@DATA@", json},
      {"@VIEWER@", std::string(kViewerJs, kViewerJsSize)}, {"@THREE_VERSION@", kThreeVersion},
      {"@THREE_LICENSE@", std::string(kThreeLicense, kThreeLicenseSize)}};
  std::string page;
  page.reserve(tmpl.size() + importmap.size() + json.size() + kViewerJsSize + kThreeLicenseSize);
  std::size_t from = 0;
  for (const auto& [mark, text] : parts) {
    const std::size_t at = tmpl.find(mark, from);
    if (at == std::string::npos) continue;  // a template without it (checked by the tests)
    page.append(tmpl, from, at - from);
    page += text;
    from = at + std::strlen(mark);
  }
  page.append(tmpl, from, std::string::npos);
  return page;
}

}  // namespace

Result<std::string> scenePage(const perception::SceneDescription& scene, const perception::SceneResult& result,
                              const PageLimits& limits) {
  Json j;
  j.begin('{').key("kind").value("scene").key("title").value("scene " + result.constraints.source_scene);
  std::size_t total = 0;
  for (const auto& c : result.clouds) total += static_cast<std::size_t>(c.points_base.cols());
  const std::size_t stride = std::max<std::size_t>(1, (total + limits.cloud_points - 1) / std::max<std::size_t>(1, limits.cloud_points));
  j.key("objects").begin('[');
  for (const auto& c : result.clouds) {
    const perception::BoxFit* fit = nullptr;
    for (const auto& f : result.fits)
      if (f.id == c.id) fit = &f;
    std::vector<float> points;
    for (Eigen::Index i = 0; i < c.points_base.cols(); i += static_cast<Eigen::Index>(stride))
      for (int k = 0; k < 3; ++k) points.push_back(static_cast<float>(c.points_base(k, i)));
    j.begin('{').key("id").value(static_cast<long long>(c.id)).key("name").value(c.name);
    j.key("role").value(perception::toString(c.role)).key("color").vec3(idColour(c.id));
    j.key("points").floats(points);
    j.key("box");
    if (fit) {
      writeBox(j, fit->name, fit->id, fit->box.center_base, fit->box.R_base_box, fit->box.size_m, toString(fit->source.method));
    } else {
      j.null();
    }
    // the summary row (perception/README.md#the-report) and the warnings that name the object
    j.key("summary").begin('{');
    j.key("points").value(static_cast<long long>(c.points_base.cols())).key("raw_points").value(c.raw_points);
    j.key("mask_pixels").value(c.mask_pixels).key("views").value(c.views.size()).key("cameras_seeing").value(c.cameras_seeing);
    j.key("valid_depth_share").value(c.shares.valid()).key("consistent_depth_share").value(c.shares.consistent());
    j.key("margin").value(c.margin_m);
    if (fit) {
      j.key("method").value(toString(fit->source.method)).key("size_m").vec3(fit->box.size_m);
      j.key("completed").value(fit->completed).key("silhouette_growth_m").value(fit->silhouette_growth_m);
    }
    std::vector<std::string> mine;
    for (const auto& w : result.warnings)
      if (w.find(c.name) != std::string::npos) mine.push_back(w);
    j.key("warnings").array(mine);
    j.end('}');
    j.end('}');
  }
  j.end(']');
  j.key("stride").value(stride);
  j.key("table");
  if (result.table) {
    // a patch around the objects: their box centres projected onto the plane
    const Eigen::Vector3d n = result.table->normal;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double extent = 0.3;
    for (const auto& f : result.fits) mean += f.box.center_base;
    if (!result.fits.empty()) mean /= static_cast<double>(result.fits.size());
    for (const auto& f : result.fits) extent = std::max(extent, (f.box.center_base - mean).norm() + f.box.size_m.norm());
    const Eigen::Vector3d center = mean - (n.dot(mean) - result.table->offset_m) * n;
    j.begin('{').key("name").value(result.table->name).key("normal").vec3(n).key("offset").value(result.table->offset_m);
    j.key("center").vec3(center).key("size").value(2 * extent).end('}');
  } else {
    j.null();
  }
  writeConstraints(j, result.constraints);
  j.key("cameras").begin('[');
  for (const auto& cam : scene.cameras) {
    const auto& m = cam.model;
    j.begin('{').key("name").value(m.name).key("width").value(m.width).key("height").value(m.height);
    j.key("K").matrix(m.K).key("T").matrix(m.T_base_camera.matrix()).end('}');
  }
  j.end(']');
  j.key("warnings").array(result.warnings);
  j.end('}');
  return assemble("Tangent scene: " + result.constraints.source_scene, j.str());
}

Result<std::string> robotPage(const RobotModel& model, const SphereCover& cover, const Eigen::VectorXd& q,
                              const std::vector<LinkCoverStats>& stats, const PageLimits& limits) {
  if (auto why = model.checkConfiguration(q); !why.empty()) return Diagnostics{{"", 0, 0, "q", why}};
  Json j;
  std::vector<int> drawn;
  std::vector<std::string> warnings;
  j.begin('{').key("kind").value("robot").key("title").value("robot " + model.name());
  j.key("robot").begin('{').key("name").value(model.name());
  writeLinks(j, model, cover, stats, limits, &drawn, &warnings);
  Kinematics kin(model);
  kin.update(q);
  j.key("poses").begin('[');
  for (int link : drawn) j.matrix(kin.T_base_link(link).matrix());
  j.end(']');
  j.key("q").array(std::vector<double>(q.data(), q.data() + q.size()));
  j.key("spheres_total").value(cover.sphereCount()).key("tolerance_m").value(cover.tolerance_m);
  j.end('}');
  j.key("warnings").array(warnings);
  j.end('}');
  return assemble("Tangent robot: " + model.name(), j.str());
}

Result<std::string> replayPage(const std::string& csv_path, const RobotModel& model, const SphereCover& cover,
                               const ConstraintSet& scene, const AtacomFilter& filter, const PageLimits& limits) {
  std::ifstream in(csv_path);
  if (!in) return Diagnostics{{csv_path, 0, 0, "", "cannot open replay CSV"}};
  const int n = model.dof();
  std::string line;
  std::vector<std::string> header;
  if (!std::getline(in, line)) return Diagnostics{{csv_path, 1, 0, "", "empty replay CSV"}};
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  auto column = [&](const std::string& name) {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int t_col = column("t"), status_col = column("status");
  std::vector<int> q_cols, a_cols, dq_cols;
  for (int i = 0; i < n; ++i) {
    q_cols.push_back(column("q_" + std::to_string(i)));
    a_cols.push_back(column("a_" + std::to_string(i)));
    dq_cols.push_back(column("dq_" + std::to_string(i)));
    if (q_cols.back() < 0)
      return Diagnostics{{csv_path, 1, 0, "", "no column q_" + std::to_string(i) + " (the robot has " + std::to_string(n) +
                                                  " joints)"}};
  }
  if (t_col < 0) return Diagnostics{{csv_path, 1, 0, "", "no column t"}};
  const bool has_a = std::all_of(a_cols.begin(), a_cols.end(), [](int c) { return c >= 0; });
  const bool has_dq = std::all_of(dq_cols.begin(), dq_cols.end(), [](int c) { return c >= 0; });
  struct Row {
    double t;
    Eigen::VectorXd q, a, dq;
    std::string status;
  };
  std::vector<Row> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != header.size())
      return Diagnostics{{csv_path, lineno, 0, "", "expected " + std::to_string(header.size()) + " columns, got " +
                                                       std::to_string(cells.size())}};
    auto number = [&](int c, double* v) {
      char* end = nullptr;
      *v = std::strtod(cells[static_cast<std::size_t>(c)].c_str(), &end);
      return end && *end == '\0' && !cells[static_cast<std::size_t>(c)].empty();
    };
    Row r;
    r.q.resize(n);
    r.a = Eigen::VectorXd::Zero(n);
    r.dq = Eigen::VectorXd::Zero(n);
    if (!number(t_col, &r.t) || !std::isfinite(r.t))
      return Diagnostics{{csv_path, lineno, t_col + 1, "t", "not a finite number"}};
    for (int i = 0; i < n; ++i) {
      double v = 0;
      if (!number(q_cols[static_cast<std::size_t>(i)], &v) || !std::isfinite(v))
        return Diagnostics{{csv_path, lineno, q_cols[static_cast<std::size_t>(i)] + 1, "q_" + std::to_string(i),
                            "not a finite number"}};
      r.q[i] = v;
      if (has_a && number(a_cols[static_cast<std::size_t>(i)], &v)) r.a[i] = v;
      if (has_dq && number(dq_cols[static_cast<std::size_t>(i)], &v)) r.dq[i] = v;
    }
    if (status_col >= 0) r.status = cells[static_cast<std::size_t>(status_col)];
    rows.push_back(std::move(r));
  }
  if (rows.empty()) return Diagnostics{{csv_path, lineno, 0, "", "no rows"}};
  // every n-th step, and the last one
  const std::size_t stride = std::max<std::size_t>(1, (rows.size() + limits.replay_frames - 1) / limits.replay_frames);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < rows.size(); i += stride) kept.push_back(i);
  if (kept.back() != rows.size() - 1) kept.push_back(rows.size() - 1);

  // the rows at every kept step: those touching (k > -tau) at some step are plotted
  RowSet probe = filter.rowSet();
  const int m = probe.rows();
  const double tau = filter.config().atacom.tau;
  Eigen::VectorXd k(m), psi(m);
  Eigen::MatrixXd J(m, n);
  std::vector<std::vector<float>> k_all(static_cast<std::size_t>(m));
  std::vector<double> k_max(kept.size());
  std::vector<double> row_max(static_cast<std::size_t>(m), -1e300);
  Kinematics kin(model);
  std::vector<int> drawn;
  for (std::size_t i = 0; i < model.links().size(); ++i)
    if (!model.links()[i].geometry.empty() || cover.find(model.links()[i].name)) drawn.push_back(static_cast<int>(i));
  std::vector<float> poses;
  for (std::size_t f = 0; f < kept.size(); ++f) {
    // configurations outside the joint limits are drawn as they are: an unfiltered replay shows
    // where the policy alone would have gone (its joint limit rows are violated)
    const Row& r = rows[kept[f]];
    probe.evaluate(r.q, k, J, psi);
    k_max[f] = k.maxCoeff();
    for (int i = 0; i < m; ++i) {
      k_all[static_cast<std::size_t>(i)].push_back(static_cast<float>(k[i]));
      row_max[static_cast<std::size_t>(i)] = std::max(row_max[static_cast<std::size_t>(i)], k[i]);
    }
    kin.update(r.q);
    for (int link : drawn) {
      const Eigen::Isometry3d& T = kin.T_base_link(link);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 4; ++b) poses.push_back(static_cast<float>(T.matrix()(a, b)));
    }
  }
  // the rows that touch at some step, the closest first; at least the 6 closest (the air hockey
  // rows keep well off their bounds and touch at none: their margins are what one looks at)
  std::vector<int> plotted;
  for (int i = 0; i < m; ++i)
    if (row_max[static_cast<std::size_t>(i)] > kOffRow / 2) plotted.push_back(i);  // live slots never set are off
  std::stable_sort(plotted.begin(), plotted.end(), [&](int a, int b) {
    return row_max[static_cast<std::size_t>(a)] > row_max[static_cast<std::size_t>(b)];
  });
  std::size_t keep = 0;
  while (keep < plotted.size() && row_max[static_cast<std::size_t>(plotted[keep])] > -tau) ++keep;
  plotted.resize(std::min(plotted.size(), std::min<std::size_t>(48, std::max<std::size_t>(keep, 6))));

  Json j;
  std::vector<std::string> warnings;
  std::vector<int> links_drawn;
  j.begin('{').key("kind").value("replay").key("title").value("replay " + csv_path);
  j.key("robot").begin('{').key("name").value(model.name());
  writeLinks(j, model, cover, {}, limits, &links_drawn, &warnings);
  j.end('}');
  writeConstraints(j, scene);
  j.key("replay").begin('{');
  j.key("csv").value(csv_path).key("steps").value(rows.size()).key("stride").value(stride).key("tau").value(tau);
  j.key("dof").value(n).key("joint_names").begin('[');
  for (const auto& l : model.limits()) j.value(l.name);
  j.end(']');
  std::vector<float> t, a, dq;
  std::vector<std::string> status;
  for (std::size_t f : kept) {
    t.push_back(static_cast<float>(rows[f].t));
    for (int i = 0; i < n; ++i) {
      a.push_back(static_cast<float>(rows[f].a[i]));
      dq.push_back(static_cast<float>(rows[f].dq[i]));
    }
    status.push_back(rows[f].status);
  }
  j.key("t").floats(t).key("has_policy").value(has_a).key("dq_policy").floats(a).key("has_safe").value(has_dq);
  j.key("dq_safe").floats(dq).key("status").array(status).key("poses").floats(poses);
  std::vector<float> kmax_f(k_max.begin(), k_max.end());
  j.key("k_max").floats(kmax_f);
  int touched = 0;
  for (int i = 0; i < m; ++i) touched += row_max[static_cast<std::size_t>(i)] > -tau;
  j.key("rows_touched").value(touched).key("rows_total").value(m);
  j.key("rows").begin('[');
  for (int row : plotted) {
    const RowInfo& info = probe.info()[static_cast<std::size_t>(row)];
    j.begin('{').key("index").value(row).key("name").value(probe.describe(row)).key("type").value(toString(info.type));
    j.key("link").value(info.link >= 0 ? probe.linkName(info.link) : std::string());
    j.key("sphere").value(info.sphere).key("object").value(info.object);
    j.key("other_link").value(info.other_link >= 0 ? probe.linkName(info.other_link) : std::string());
    j.key("other_sphere").value(info.other_sphere);
    j.key("k").floats(k_all[static_cast<std::size_t>(row)]);
    j.end('}');
  }
  j.end(']');
  j.end('}');
  j.key("warnings").array(warnings);
  j.end('}');
  return assemble("Tangent replay: " + csv_path, j.str());
}

Diagnostics savePage(const std::string& html, const std::string& path) { return detail::writeTextFileAtomic(path, html); }

}  // namespace tangent::view
