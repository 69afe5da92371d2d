// CASPR XML models → robot descriptions (conventions in include/cdpr/io/caspr_import.hpp).
#include "cdpr/io/caspr_import.hpp"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <utility>
#include <vector>

#include "cdpr/core/error.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// Where an element is in its document, for the messages: "cable_set[original]/cable_ideal[3]".
struct Where {
  std::string file;
  std::string path;
};

[[noreturn]] void refuse(const Where& where, const XMLElement* element, const std::string& value,
                         const std::string& expected) {
  throw InputError(where.path, value, expected, where.file,
                   element != nullptr ? element->GetLineNum() : -1);
}

std::string child_where(const std::string& path, std::string_view name) {
  return path.empty() ? std::string(name) : path + "/" + std::string(name);
}

std::string text_of(const XMLElement* e) {
  const char* t = e->GetText();
  return t != nullptr ? std::string(t) : std::string();
}

std::string shown(std::string text) {
  if (!detail::is_valid_utf8(text)) return detail::describe_invalid_utf8(text);
  constexpr std::size_t kMax = 60;
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text.empty() ? "nothing" : "'" + text + "'";
}

const XMLElement* required_child(const XMLElement* parent, const char* name, const Where& where,
                                 const std::string& expected) {
  const XMLElement* child = parent->FirstChildElement(name);
  if (child == nullptr)
    refuse({where.file, child_where(where.path, name)}, parent, "nothing", expected);
  return child;
}

// Finite decimal numbers separated by white space, exactly `count` of them.
std::vector<double> numbers(const XMLElement* e, const Where& where, std::size_t count,
                            const std::string& unit) {
  const std::string text = text_of(e);
  const std::string expected =
      (count == 1 ? std::string("a finite number") : std::to_string(count) + " finite numbers") +
      " (" + unit + ")";
  std::vector<double> out;
  const char* p = text.c_str();
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(v) ||
        (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r'))
      refuse(where, e, shown(text), expected);
    out.push_back(v);
    p = end;
  }
  if (out.size() != count) refuse(where, e, shown(text), expected);
  return out;
}

double number_child(const XMLElement* parent, const char* name, const Where& where,
                    const std::string& unit) {
  const Where w{where.file, child_where(where.path, name)};
  return numbers(required_child(parent, name, where, "a finite number (" + unit + ")"), w, 1,
                 unit)[0];
}

Vector3 vector_child(const XMLElement* parent, const char* name, const Where& where,
                     const std::string& unit) {
  const Where w{where.file, child_where(where.path, name)};
  const std::vector<double> v =
      numbers(required_child(parent, name, where, "3 finite numbers (" + unit + ")"), w, 3, unit);
  return Vector3(v[0], v[1], v[2]);
}

// cdpr is SI only: a unit annotation anywhere that is not SI would silently scale the robot.
void check_units(const XMLElement* e, const std::string& file) {
  static const char* const kSi[] = {"m",      "kg",    "N",      "s",     "rad", "kg*m^2",
                                    "kg m^2", "kgm^2", "kg.m^2", "m/s^2", "N*m", "SI"};
  for (const XMLElement* c = e; c != nullptr; c = c->NextSiblingElement()) {
    for (const char* attribute : {"unit", "units"}) {
      const char* value = c->Attribute(attribute);
      if (value == nullptr) continue;
      bool si = false;
      for (const char* ok : kSi) si = si || std::strcmp(value, ok) == 0;
      if (!si)
        throw InputError(std::string(c->Name()) + "@" + attribute, shown(value),
                         "SI units (m, kg, N, s, rad): cdpr does not convert units", file,
                         c->GetLineNum());
    }
    if (c->FirstChildElement() != nullptr) check_units(c->FirstChildElement(), file);
  }
}

void parse_document(XMLDocument& doc, const std::string& text, const std::string& file) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    const char* message = doc.ErrorStr();
    throw InputError("XML syntax", shown(message != nullptr ? message : "unreadable"),
                     "a well-formed XML document", file, doc.ErrorLineNum());
  }
  if (doc.RootElement() == nullptr)
    throw InputError("", "no root element", "a CASPR XML model", file, 1);
  check_units(doc.RootElement(), file);
}

struct Body {
  std::string name;
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia_com = Matrix3::Identity();
};

// `digits` significant digits: 10 give back what a user typed, 6 are enough for a derived value.
std::string digits_text(double value, int digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string matrix_text(const Matrix3& m, int digits) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r)
    s += std::string(r ? "; " : "") + digits_text(m(r, 0), digits) + " " +
         digits_text(m(r, 1), digits) + " " + digits_text(m(r, 2), digits);
  return s + "]";
}

// The inertia about the CoM that ref="joint" implies must be one (positive definite, as RobotModel
// requires). Refused here, naming what the user wrote and what was computed from it: the numbers
// of the shifted matrix appear nowhere in the file.
void check_shifted_inertia(const Body& body, const Matrix3& about_joint, const XMLElement* element,
                           const Where& where) {
  const Matrix3& shifted = body.inertia_com;
  if (!shifted.allFinite()) return;  // RobotModel names non-finite values
  const double scale = std::max(shifted.cwiseAbs().maxCoeff(), about_joint.cwiseAbs().maxCoeff());
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(shifted, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (smallest > 1e-12 * scale) return;
  refuse(where, element,
         "the inertia about the joint (ref=\"joint\") " + matrix_text(about_joint, 10) +
             " kg*m^2, " + "shifted to the CoM by the parallel-axis theorem with mass " +
             format_number(body.mass) + " kg and com_location [" + format_number(body.com[0]) +
             " " + format_number(body.com[1]) + " " + format_number(body.com[2]) +
             "] m, gives I_com = I_joint - m*(|c|^2*1 - c*c^T) = " + matrix_text(shifted, 6) +
             " kg*m^2 (smallest eigenvalue " + digits_text(smallest, 6) + ")",
         "an inertia about the joint at least the mass's own moment m*(|c|^2*1 - c*c^T) about it, "
         "so that the inertia about the CoM is positive definite (or ref=\"com\" if the values "
         "are about the CoM)");
}

Body read_body(const std::string& text, const std::string& file) {
  XMLDocument doc;
  parse_document(doc, text, file);
  const XMLElement* root = doc.RootElement();
  // CASPR writes <bodies_system><links>...</links></bodies_system>; older files start at <links>.
  const XMLElement* links = root;
  std::string path = "links";
  if (std::strcmp(root->Name(), "links") != 0) {
    if (std::strcmp(root->Name(), "bodies_system") != 0)
      refuse({file, root->Name()}, root, "<" + std::string(root->Name()) + ">",
             "a CASPR bodies file (<bodies_system> or <links>)");
    links = required_child(root, "links", {file, "bodies_system"}, "a <links> element");
    path = "bodies_system/links";
  }
  std::vector<const XMLElement*> rigid;
  for (const XMLElement* c = links->FirstChildElement(); c != nullptr;
       c = c->NextSiblingElement()) {
    if (std::strcmp(c->Name(), "link_rigid") != 0)
      refuse({file, child_where(path, c->Name())}, c, "a <" + std::string(c->Name()) + "> link",
             "only <link_rigid> links (cdpr models one rigid platform)");
    rigid.push_back(c);
  }
  if (rigid.size() != 1)
    refuse({file, path}, rigid.size() > 1 ? rigid[1] : links,
           std::to_string(rigid.size()) + " <link_rigid> links",
           "exactly one rigid link: cdpr models one platform, not a multi-link system");
  const XMLElement* link = rigid.front();
  const Where where{file, path + "/link_rigid"};
  Body body;
  if (const char* name = link->Attribute("name"); name != nullptr) {
    // The name reaches robot files, JSON outputs and the replay page: all UTF-8.
    detail::require_utf8(name, where.path + "@name", file, link->GetLineNum());
    body.name = name;
  }
  if (const char* num = link->Attribute("num"); num == nullptr || std::string(num) != "1")
    refuse({file, where.path + "@num"}, link, shown(num != nullptr ? num : ""), "1 (link 1)");

  const XMLElement* joint = required_child(link, "joint", where, "a <joint type=...> element");
  const std::string type = joint->Attribute("type") != nullptr ? joint->Attribute("type") : "";
  if (type != "SPATIAL_EULER_XYZ" && type != "SPATIAL_QUATERNION" && type != "SPATIAL")
    refuse({file, where.path + "/joint@type"}, joint, shown(type),
           "a 6-DoF spatial joint (SPATIAL_EULER_XYZ, SPATIAL_QUATERNION or SPATIAL)");

  const XMLElement* parent = required_child(link, "parent", where, "a <parent> element");
  const Where parent_where{file, where.path + "/parent"};
  const double parent_num = number_child(parent, "num", parent_where, "link number");
  if (parent_num != 0.0)
    refuse({file, parent_where.path + "/num"}, parent->FirstChildElement("num"),
           format_number(parent_num), "0 (the base): cdpr's platform hangs from the base only");
  const Vector3 parent_location = vector_child(parent, "location", parent_where, "m");
  if (!parent_location.isZero(0.0))
    refuse({file, parent_where.path + "/location"}, parent->FirstChildElement("location"),
           shown(text_of(parent->FirstChildElement("location"))),
           "0 0 0: cdpr's world frame is the base frame, with the joint at its origin");

  const XMLElement* physical = required_child(link, "physical", where, "a <physical> element");
  const Where physical_where{file, where.path + "/physical"};
  body.mass = number_child(physical, "mass", physical_where, "kg");
  body.com = vector_child(physical, "com_location", physical_where, "m");
  const XMLElement* inertia =
      required_child(physical, "inertia", physical_where, "an <inertia ref=...> element");
  const Where inertia_where{file, physical_where.path + "/inertia"};
  auto component = [&](const char* name) {
    return number_child(inertia, name, inertia_where, "kg*m^2");
  };
  const double ixx = component("Ixx"), iyy = component("Iyy"), izz = component("Izz");
  const double ixy = component("Ixy"), ixz = component("Ixz"), iyz = component("Iyz");
  Matrix3 i_ref;
  i_ref << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  const std::string ref = inertia->Attribute("ref") != nullptr ? inertia->Attribute("ref") : "";
  if (ref == "com") {
    body.inertia_com = i_ref;
  } else if (ref == "joint") {  // parallel axis theorem, from the joint origin to the CoM
    const Vector3& c = body.com;
    body.inertia_com =
        i_ref - body.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    check_shifted_inertia(body, i_ref, inertia, inertia_where);
  } else {
    refuse({file, inertia_where.path + "@ref"}, inertia, shown(ref), "com or joint");
  }
  return body;
}

const XMLElement* find_cable_set(const XMLElement* root, const std::string& wanted,
                                 const std::string& file) {
  std::string ids;
  for (const XMLElement* s = root->FirstChildElement("cable_set"); s != nullptr;
       s = s->NextSiblingElement("cable_set")) {
    const char* id = s->Attribute("id");
    if (id != nullptr && wanted == id) return s;
    ids += (ids.empty() ? "" : ", ") + std::string(id != nullptr ? id : "?");
  }
  refuse({file, "cables/cable_set"}, root, "no cable set '" + wanted + "'",
         ids.empty() ? std::string("a <cable_set> element") : "one of: " + ids);
}

std::vector<model::CableDescription> read_cables(const std::string& text, const std::string& file,
                                                 const Vector3& com, std::string& cable_set) {
  XMLDocument doc;
  parse_document(doc, text, file);
  const XMLElement* root = doc.RootElement();
  if (std::strcmp(root->Name(), "cables") != 0)
    refuse({file, root->Name()}, root, "<" + std::string(root->Name()) + ">",
           "a CASPR cables file (<cables>)");
  if (cable_set.empty()) {
    const char* id = root->Attribute("default_cable_set");
    if (id == nullptr)
      refuse({file, "cables@default_cable_set"}, root, "nothing",
             "a default cable set, or --cable-set ID");
    cable_set = id;
  }
  detail::require_utf8(cable_set, "cables@default_cable_set", file, root->GetLineNum());
  const XMLElement* set = find_cable_set(root, cable_set, file);
  const std::string set_path = "cable_set[" + cable_set + "]";

  std::vector<model::CableDescription> cables;
  int index = 0;
  for (const XMLElement* c = set->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    ++index;
    const char* name = c->Attribute("name");
    if (name != nullptr)
      detail::require_utf8(name, set_path + "/" + c->Name() + "@name", file, c->GetLineNum());
    const Where where{file, set_path + "/" + c->Name() + "[" + std::to_string(index) + "]" +
                                (name != nullptr ? " (" + std::string(name) + ")" : "")};
    if (std::strcmp(c->Name(), "cable_ideal") != 0)
      refuse(where, c, "a <" + std::string(c->Name()) + "> cable",
             "<cable_ideal> cables (cdpr's cables are massless and inextensible)");
    const std::string reference =
        c->Attribute("attachment_reference") != nullptr ? c->Attribute("attachment_reference") : "";
    if (reference != "joint" && reference != "com")
      refuse({file, where.path + "@attachment_reference"}, c, shown(reference), "joint or com");

    model::CableDescription cable;
    const XMLElement* properties = required_child(c, "properties", where, "a <properties> element");
    const Where properties_where{file, where.path + "/properties"};
    cable.tension_min = number_child(properties, "force_min", properties_where, "N");
    cable.tension_max = number_child(properties, "force_max", properties_where, "N");

    const XMLElement* attachments =
        required_child(c, "attachments", where, "an <attachments> element");
    const Where attachments_where{file, where.path + "/attachments"};
    std::vector<const XMLElement*> points;
    const XMLElement* pulley = nullptr;
    for (const XMLElement* a = attachments->FirstChildElement(); a != nullptr;
         a = a->NextSiblingElement()) {
      // A swivel pulley on the base replaces the link-0 point: its fixed_location is where the
      // cable enters it (CASPR's BaseRotatingPulleyAttachment, the same geometry as cdpr's).
      if (std::strcmp(a->Name(), "base_rotating_pulley") == 0 && pulley == nullptr &&
          points.empty()) {
        pulley = a;
        continue;
      }
      if (std::strcmp(a->Name(), "attachment") != 0)
        refuse({file, attachments_where.path + "/" + a->Name()}, a,
               "a <" + std::string(a->Name()) + ">",
               "plain <attachment> points, or one <base_rotating_pulley> first: cdpr models "
               "straight cables over at most one swivel pulley");
      points.push_back(a);
    }
    const std::size_t wanted = pulley != nullptr ? 1 : 2;
    if (points.size() != wanted)
      refuse(attachments_where, points.size() > wanted ? points[wanted] : attachments,
             std::to_string(points.size()) + " attachment points" +
                 (pulley != nullptr ? " after a <base_rotating_pulley>" : ""),
             pulley != nullptr ? "exactly 1 (an attachment point on link 1): no routing"
                               : "exactly 2 (a drawing point on link 0, an attachment point on "
                                 "link 1): no routing");
    bool have_anchor = false, have_attachment = false;
    if (pulley != nullptr) {
      const Where pulley_where{file, attachments_where.path + "/base_rotating_pulley"};
      model::PulleyDescription p;
      cable.anchor_world = vector_child(pulley, "fixed_location", pulley_where, "m");
      p.radius = number_child(pulley, "pulley_radius", pulley_where, "m");
      if (!(p.radius > 0.0))  // 0 would read as "no pulley"
        refuse({file, pulley_where.path + "/pulley_radius"},
               pulley->FirstChildElement("pulley_radius"), format_number(p.radius),
               "a radius > 0 (m)");
      p.axis_world = vector_child(pulley, "cable_entry_vector", pulley_where, "a direction");
      cable.pulley = p;
      have_anchor = true;
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Where point_where{
          file, attachments_where.path + "/attachment[" + std::to_string(k + 1) + "]"};
      const double link = number_child(points[k], "link", point_where, "link number");
      const Vector3 location = vector_child(points[k], "location", point_where, "m");
      if (link == 0.0 && !have_anchor) {
        cable.anchor_world = location;  // the base has no CoM offset
        have_anchor = true;
      } else if (link == 1.0 && !have_attachment) {
        cable.attachment_platform = reference == "com" ? Vector3(com + location) : location;
        have_attachment = true;
      } else {
        refuse({file, point_where.path + "/link"}, points[k]->FirstChildElement("link"),
               format_number(link), "one attachment on link 0 (base) and one on link 1");
      }
    }
    cables.push_back(cable);
  }
  return cables;
}

}  // namespace

CasprModel parse_caspr(const std::string& bodies_xml, const std::string& bodies_file,
                       const std::string& cables_xml, const std::string& cables_file,
                       const std::string& cable_set) {
  const Body body = read_body(bodies_xml, bodies_file);
  CasprModel out;
  out.cable_set = cable_set;
  model::RobotDescription& d = out.robot;
  d.name = body.name;
  d.gravity = 9.81;  // CASPR's gravity, along −z of the base frame
  d.mass = body.mass;
  d.com_platform = body.com;
  d.inertia_com_platform = body.inertia_com;
  d.cables = read_cables(cables_xml, cables_file, body.com, out.cable_set);
  // What RobotModel refuses belongs to one of the two files: the platform to the bodies, the
  // cables (their number, limits, points) to the cables file.
  try {
    const model::RobotModel check(d);
  } catch (const InputError& error) {
    const bool platform = error.field().rfind("platform", 0) == 0;
    throw error.in_file(platform ? bodies_file : cables_file);
  }
  return out;
}

CasprModel load_caspr(const std::string& bodies_path, const std::string& cables_path,
                      const std::string& cable_set) {
  return parse_caspr(detail::read_text_file(bodies_path, "CASPR bodies file (XML)"), bodies_path,
                     detail::read_text_file(cables_path, "CASPR cables file (XML)"), cables_path,
                     cable_set);
}

}  // namespace cdpr::io
