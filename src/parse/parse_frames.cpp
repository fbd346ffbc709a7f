#include "parse/detail/parse_frames.hpp"

#include <fmt/format.h>

#include <map>
#include <set>

namespace maggi::detail {

namespace {

const char* kFrameHint =
    "a frame has `parent` (a frame, default N), `origin` (a point, default the parent's origin) and "
    "`rotation`, a "
    "list of rotations relative to the parent applied in order: `{own_z: psi}` (about the frame's own "
    "current "
    "axis), `{parent_x: a}` (about the parent's axis), `{axis: [ax, ay, az], angle: th}` (axis in the "
    "parent's "
    "components) or `{dcm: [[..], [..], [..]]}` (columns: the frame's axes in the parent's components)";
const char* kPointHint =
    "a point has `at: [a, b, c]` (in q and t), `frame` (the axes of `at`, default N) and `from` (a point, "
    "default "
    "the origin of `frame`, or O)";
const char* kJointHint =
    "a joint has `type` (revolute or prismatic), `parent` (a frame, default N), `child` (the new frame it "
    "makes), "
    "`axis` (x, y or z of the parent), `coordinate` (the angle or distance, in q and t) and `at` (a point, "
    "the "
    "child's origin; default the parent's origin)";
const char* kWheelHint =
    "a wheel has `body` (the rolling body), `centre` (a point), `axle: {frame: F, axis: y}`, `radius` and, "
    "for a "
    "torus, `tube` (the tube's radius); `no_slip: full` (both horizontal directions, default) or `lateral` "
    "(a knife "
    "edge: only across the wheel); for full, `rows: ground` (along N's x and y, default) or `wheel` (rolling "
    "and "
    "lateral directions); `ground: {height: h(x, y)}` for a plane other than z = 0, with `contact: [X, Y]` "
    "(two coordinates, the contact's x and y) for a curved ground";
const char* kGroundHint =
    "`ground: {height: \"h0 + sx*x + sy*y\"}` (a plane z = h(x, y), x and y a ground point's space "
    "coordinates) or, for a curved ground, `ground: {height: \"k*(x^2 + y^2)\", contact: [xc, yc]}` with xc, "
    "yc two declared coordinates, the contact point's x and y";
const char* kClosureHint = "a closure has `points: [P, Q]`, the two points the loop brings together";

// Keys of a mapping, each once and from `allowed`; false after reporting.
bool keys_of(const YAML::Node& item, const std::set<std::string>& allowed, const char* what, const char* hint,
             const YamlReader& r, std::map<std::string, YAML::Node>& out,
             std::map<std::string, SourceLoc>& locs) {
  if (!item.IsMap()) {
    r.d.error(r.loc(item), fmt::format("{} must be a mapping", what), hint);
    return false;
  }
  bool ok = true;
  for (auto it = item.begin(); it != item.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!allowed.count(k)) {
      r.d.error(r.loc(it->first), fmt::format("unknown key '{}' in {}", k, what), hint);
      ok = false;
    } else if (out.count(k)) {
      r.d.error(r.loc(it->first), fmt::format("duplicate key '{}' in {}", k, what), "give each key once");
      ok = false;
    } else {
      out[k] = it->second;
      locs[k] = r.loc(it->first);
    }
  }
  return ok;
}

// A name of a frame or point: a reference, checked by src/kinematics.
bool name_of(const YAML::Node& n, const char* what, const YamlReader& r, std::string& out) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    r.d.error(r.loc(n), fmt::format("{} must be a name", what),
              fmt::format("write the {} by its name", what));
    return false;
  }
  out = n.Scalar();
  return true;
}

// An optional key naming a frame or point: absent, true with `out` and `at` untouched; present, its
// name and location; false after reporting.
bool optional_name(std::map<std::string, YAML::Node>& k, const char* key, const char* what,
                   const YamlReader& r, std::string& out, SourceLoc& at) {
  if (!k.count(key)) return true;
  if (!name_of(k[key], what, r, out)) return false;
  at = r.loc(k[key]);
  return true;
}

bool mapping_of_names(const YAML::Node& map, const char* key, const char* hint, const YamlReader& r) {
  if (map.IsMap()) return true;
  r.d.error(r.loc(map), fmt::format("{} must be a mapping of name: definition", key), hint);
  return false;
}

// A new frame or point name: an identifier, not N/O, unique among its kind.
bool new_name(const std::string& name, const SourceLoc& l, const char* kind, const char* reserved,
              std::map<std::string, SourceLoc>& seen, const YamlReader& r) {
  if (!r.check_identifier(name, l, kind)) return false;
  if (name == reserved) {
    r.d.error(l, fmt::format("{} name '{}' is predefined", kind, name),
              std::string(reserved) == std::string("N") ? "N is the space axes; name the frame otherwise"
                                                        : "O is the fixed origin; name the point otherwise");
    return false;
  }
  auto [it, fresh] = seen.emplace(name, l);
  if (!fresh) {
    r.d.error(l, fmt::format("duplicate {} '{}'", kind, name),
              fmt::format("'{}' is already a {} (line {}, column {})", name, kind, it->second.line,
                          it->second.col));
    return false;
  }
  return true;
}

std::optional<FrameRotation> rotation(const YAML::Node& n, const YamlReader& r) {
  if (!n.IsMap()) {
    r.d.error(r.loc(n), "each rotation is a mapping", kFrameHint);
    return std::nullopt;
  }
  if (n.size() == 1) {
    auto it = n.begin();
    const std::string key = it->first.Scalar();
    if (key == "dcm") {
      // a copy (a YAML::Node is a handle): it-> yields a temporary, and a reference into it dangles
      const YAML::Node m = it->second;
      DcmRotation rot;
      bool ok = m.IsSequence() && m.size() == 3;
      for (size_t i = 0; ok && i < 3; ++i) ok = m[i].IsSequence() && m[i].size() == 3;
      if (!ok) {
        r.d.error(r.loc(m), "a dcm is a 3 x 3 list of expressions", kFrameHint);
        return std::nullopt;
      }
      for (size_t i = 0; i < 3; ++i)
        for (size_t j = 0; j < 3; ++j) rot.dcm[i][j] = r.expression(m[i][j], "dcm entry");
      return rot;
    }
    for (const char* prefix : {"own_", "parent_"}) {
      const std::string p = prefix;
      if (key.size() == p.size() + 1 && key.compare(0, p.size(), p) == 0 &&
          axis_index(key.substr(p.size())) >= 0) {
        ElementaryFrameRotation rot;
        rot.own_axis = p == "own_";
        rot.axis = axis_index(key.substr(p.size()));
        rot.angle = r.expression(it->second, "rotation angle");
        return rot;
      }
    }
    r.d.error(r.loc(it->first), fmt::format("unknown rotation '{}'", key), kFrameHint);
    return std::nullopt;
  }
  std::map<std::string, YAML::Node> k;
  std::map<std::string, SourceLoc> locs;
  if (!keys_of(n, {"axis", "angle"}, "an axis-angle rotation", kFrameHint, r, k, locs)) return std::nullopt;
  if (!k.count("axis") || !k.count("angle")) {
    r.d.error(r.loc(n), "an axis-angle rotation needs `axis` and `angle`", kFrameHint);
    return std::nullopt;
  }
  AxisAngleRotation rot;
  rot.axis = r.vector(k["axis"], "rotation axis");
  rot.angle = r.expression(k["angle"], "rotation angle");
  return rot;
}

}  // namespace

int axis_index(const std::string& name) {
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  return -1;
}

void read_frames(const YAML::Node& map, const YamlReader& r, ModelSpec& s) {
  if (!mapping_of_names(map, "frames", kFrameHint, r)) return;
  std::map<std::string, SourceLoc> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    FrameSpec f;
    f.name = it->first.Scalar();
    f.loc = r.loc(it->first);
    if (!new_name(f.name, f.loc, "frame", "N", seen, r)) continue;
    std::map<std::string, YAML::Node> k;
    std::map<std::string, SourceLoc> locs;
    if (!keys_of(it->second, {"parent", "origin", "rotation"}, "a frame", kFrameHint, r, k, locs)) continue;
    f.parent_loc = f.loc;
    if (!optional_name(k, "parent", "parent frame", r, f.parent, f.parent_loc) ||
        !optional_name(k, "origin", "origin point", r, f.origin, f.origin_loc))
      continue;
    if (k.count("rotation")) {
      const YAML::Node& rots = k["rotation"];
      if (rots.IsMap()) {
        if (auto rot = rotation(rots, r)) {
          f.rotations.push_back(*rot);
          f.rotation_locs.push_back(r.loc(rots));
        }
      } else if (rots.IsSequence()) {
        for (const auto& item : rots)
          if (auto rot = rotation(item, r)) {
            f.rotations.push_back(*rot);
            f.rotation_locs.push_back(r.loc(item));
          }
      } else {
        r.d.error(r.loc(rots), "rotation must be a list of rotations (or one rotation)", kFrameHint);
        continue;
      }
    }
    s.frames.push_back(std::move(f));
  }
}

void read_points(const YAML::Node& map, const YamlReader& r, ModelSpec& s) {
  if (!mapping_of_names(map, "points", kPointHint, r)) return;
  std::map<std::string, SourceLoc> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    PointSpec p;
    p.name = it->first.Scalar();
    p.loc = r.loc(it->first);
    if (!new_name(p.name, p.loc, "point", "O", seen, r)) continue;
    std::map<std::string, YAML::Node> k;
    std::map<std::string, SourceLoc> locs;
    if (!keys_of(it->second, {"at", "frame", "from"}, "a point", kPointHint, r, k, locs)) continue;
    if (!k.count("at")) {
      r.d.error(p.loc, fmt::format("point '{}' needs `at: [a, b, c]`", p.name), kPointHint);
      continue;
    }
    if (!optional_name(k, "frame", "frame", r, p.frame, p.frame_loc) ||
        !optional_name(k, "from", "point", r, p.from, p.from_loc))
      continue;
    p.at = r.vector(k["at"], "point offset");
    s.points.push_back(std::move(p));
  }
}

void read_joints(const YAML::Node& map, const YamlReader& r, ModelSpec& s) {
  if (!mapping_of_names(map, "joints", kJointHint, r)) return;
  std::map<std::string, SourceLoc> seen, frames;  // joints; frames (those of `frames:` and the children)
  for (const auto& f : s.frames) frames.emplace(f.name, f.loc);
  for (auto it = map.begin(); it != map.end(); ++it) {
    JointSpec j;
    j.name = it->first.Scalar();
    j.loc = r.loc(it->first);
    if (!new_name(j.name, j.loc, "joint", "", seen, r)) continue;
    std::map<std::string, YAML::Node> k;
    std::map<std::string, SourceLoc> locs;
    if (!keys_of(it->second, {"type", "parent", "child", "axis", "coordinate", "at"}, "a joint", kJointHint,
                 r, k, locs))
      continue;
    if (!k.count("type") || !k.count("child") || !k.count("axis") || !k.count("coordinate")) {
      r.d.error(j.loc, "a joint needs type, child, axis and coordinate", kJointHint);
      continue;
    }
    const std::string type = k["type"].IsScalar() ? k["type"].Scalar() : "";
    if (type == "revolute") {
      j.kind = JointSpec::Kind::revolute;
    } else if (type == "prismatic") {
      j.kind = JointSpec::Kind::prismatic;
    } else {
      r.d.error(r.loc(k["type"]), fmt::format("unknown joint type '{}'", type), kJointHint);
      continue;
    }
    j.parent_loc = j.loc;
    if (!optional_name(k, "parent", "parent frame", r, j.parent, j.parent_loc)) continue;
    if (!name_of(k["child"], "child frame", r, j.child)) continue;
    j.child_loc = r.loc(k["child"]);
    if (!new_name(j.child, j.child_loc, "frame", "N", frames, r)) continue;
    j.axis_loc = r.loc(k["axis"]);
    j.axis = k["axis"].IsScalar() ? axis_index(k["axis"].Scalar()) : -1;
    if (j.axis < 0) {
      r.d.error(j.axis_loc, "a joint axis is x, y or z of the parent frame", kJointHint);
      continue;
    }
    if (!optional_name(k, "at", "point", r, j.at, j.at_loc)) continue;
    j.coordinate = r.expression(k["coordinate"], "joint coordinate");
    s.joints.push_back(std::move(j));
  }
}

// `ground: {height: h, contact: [X, Y]}`: what the height and contact coordinates mean is checked in
// src/kinematics/ground.cpp
static bool read_ground(const YAML::Node& node, const YamlReader& r, WheelSpec& w) {
  WheelSpec::Ground g;
  g.loc = r.loc(node);
  std::map<std::string, YAML::Node> k;
  std::map<std::string, SourceLoc> locs;
  if (!keys_of(node, {"height", "contact"}, "a ground", kGroundHint, r, k, locs)) return false;
  if (!k.count("height")) {
    r.d.error(g.loc, "a ground needs `height`", kGroundHint);
    return false;
  }
  g.height = r.height(k["height"], g.x, g.y);
  if (k.count("contact")) {
    const YAML::Node& c = k["contact"];
    if (!c.IsSequence() || c.size() != 2) {
      r.d.error(r.loc(c), "`contact` is [X, Y], the two coordinates of the contact point's x and y",
                kGroundHint);
      return false;
    }
    for (int i = 0; i < 2; ++i) {
      if (!name_of(c[i], "contact coordinate", r, g.contact[i])) return false;
      g.contact_locs[i] = r.loc(c[i]);
    }
  }
  w.ground = std::move(g);
  return true;
}

void read_wheels(const YAML::Node& map, const YamlReader& r, ModelSpec& s) {
  if (!mapping_of_names(map, "wheels", kWheelHint, r)) return;
  std::map<std::string, SourceLoc> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    WheelSpec w;
    w.name = it->first.Scalar();
    w.loc = r.loc(it->first);
    if (!new_name(w.name, w.loc, "wheel", "", seen, r)) continue;
    std::map<std::string, YAML::Node> k;
    std::map<std::string, SourceLoc> locs;
    if (!keys_of(it->second, {"body", "centre", "axle", "radius", "tube", "no_slip", "rows", "ground"}, "a wheel",
                 kWheelHint, r, k, locs))
      continue;
    if (!k.count("body") || !k.count("centre") || !k.count("axle") || !k.count("radius")) {
      r.d.error(w.loc, "a wheel needs body, centre, axle and radius", kWheelHint);
      continue;
    }
    if (!name_of(k["body"], "body", r, w.body) || !name_of(k["centre"], "centre point", r, w.centre))
      continue;
    w.body_loc = r.loc(k["body"]);
    w.centre_loc = r.loc(k["centre"]);
    std::map<std::string, YAML::Node> ak;
    std::map<std::string, SourceLoc> alocs;
    w.axle_loc = r.loc(k["axle"]);
    if (!keys_of(k["axle"], {"frame", "axis"}, "an axle", kWheelHint, r, ak, alocs)) continue;
    if (!ak.count("frame") || !ak.count("axis")) {
      r.d.error(w.axle_loc, "an axle needs `frame` and `axis`", kWheelHint);
      continue;
    }
    if (!name_of(ak["frame"], "axle frame", r, w.axle_frame)) continue;
    w.axle_axis = ak["axis"].IsScalar() ? axis_index(ak["axis"].Scalar()) : -1;
    if (w.axle_axis < 0) {
      r.d.error(r.loc(ak["axis"]), "an axle axis is x, y or z of its frame", kWheelHint);
      continue;
    }
    w.radius = r.expression(k["radius"], "wheel radius");
    w.tube = ExprField{0, "", {}};
    if (k.count("tube")) w.tube = r.expression(k["tube"], "tube radius");
    if (k.count("no_slip")) {
      const std::string ns = k["no_slip"].IsScalar() ? k["no_slip"].Scalar() : "";
      if (ns == "full") {
        w.no_slip = WheelSpec::NoSlip::full;
      } else if (ns == "lateral") {
        w.no_slip = WheelSpec::NoSlip::lateral;
      } else {
        r.d.error(r.loc(k["no_slip"]), "no_slip is full or lateral", kWheelHint);
        continue;
      }
    }
    if (k.count("rows")) {
      const std::string rs = k["rows"].IsScalar() ? k["rows"].Scalar() : "";
      if (rs == "ground") {
        w.rows = WheelSpec::Rows::ground;
      } else if (rs == "wheel") {
        w.rows = WheelSpec::Rows::wheel;
      } else {
        r.d.error(r.loc(k["rows"]), "rows is ground (along N's x and y) or wheel (rolling and lateral)",
                  kWheelHint);
        continue;
      }
      if (w.no_slip == WheelSpec::NoSlip::lateral) {
        r.d.error(locs["rows"], "rows is for full no-slip: a knife edge has the lateral row only",
                  kWheelHint);
        continue;
      }
    }
    if (k.count("ground") && !read_ground(k["ground"], r, w)) continue;
    // the rows it makes are named NAME_x, NAME_y (or NAME_roll), NAME_slip, NAME_height (on a curved
    // ground NAME_plane, NAME_rim, NAME_tangent instead): reactions carry the names
    bool ok = true;
    for (const char* suffix : {"_x", "_y", "_roll", "_slip", "_height"})
      ok = ok && r.declare(w.name + suffix, w.loc, "constraint");
    if (w.ground && !w.ground->contact[0].empty())
      for (const char* suffix : {"_plane", "_rim", "_tangent"})
        ok = ok && r.declare(w.name + suffix, w.loc, "constraint");
    if (!ok) continue;
    s.wheels.push_back(std::move(w));
  }
}

void read_closures(const YAML::Node& map, const YamlReader& r, ModelSpec& s) {
  if (!mapping_of_names(map, "closures", kClosureHint, r)) return;
  for (auto it = map.begin(); it != map.end(); ++it) {
    ClosureSpec c;
    c.name = it->first.Scalar();
    c.loc = r.loc(it->first);
    bool ok = true;
    for (const char* suffix : {"_x", "_y", "_z"}) ok = ok && r.declare(c.name + suffix, c.loc, "constraint");
    if (!ok) continue;
    std::map<std::string, YAML::Node> k;
    std::map<std::string, SourceLoc> locs;
    if (!keys_of(it->second, {"points"}, "a closure", kClosureHint, r, k, locs)) continue;
    const YAML::Node& ps = k["points"];
    if (!k.count("points") || !ps.IsSequence() || ps.size() != 2) {
      r.d.error(k.count("points") ? r.loc(ps) : c.loc, "a closure needs `points: [P, Q]`, two points",
                kClosureHint);
      continue;
    }
    if (!name_of(ps[0], "point", r, c.points[0]) || !name_of(ps[1], "point", r, c.points[1])) continue;
    c.point_locs = {r.loc(ps[0]), r.loc(ps[1])};
    s.closures.push_back(std::move(c));
  }
}

}  // namespace maggi::detail
