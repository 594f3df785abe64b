#include "cellplan/srdf.h"

#include <string>

#include <tinyxml.h>

#include "cellplan/error.h"
#include "cellplan/resource_limits.h"
#include "cellplan/xacro.h"

namespace cellplan {

std::vector<AllowedCollision> read_srdf_allowed(const std::string& path, const RobotModel& model, const XacroArgs& args,
                                               const PackagePaths& packages, const std::vector<std::string>& folders) {
  // An .srdf.xacro (MoveIt configs ship them) is expanded as a robot's xacro is; an
  // error in the expanded text then has no line of the xacro.
  const bool xacro = is_xacro(path);
  std::string srdf = xacro ? expand_xacro(path, args, packages, folders).text : read_input_file(path, kMaxUrdfBytes, "SRDF file");
  if (srdf.size() > kMaxUrdfBytes) throw InputError(path, 0, "", "the expanded SRDF is larger than the limit for a description");
  // Trailing NUL bytes: TinyXML may step past a UTF-8 sequence cut at the end of the
  // text (see parse_urdf); the first NUL still ends the text.
  const std::string text = srdf + std::string(8, '\0');
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) throw InputError(path, xacro ? 0 : doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") {
    throw InputError(path, robot && !xacro ? robot->Row() : 0, "", "not an SRDF (its root element is not <robot>)");
  }
  std::vector<AllowedCollision> out;
  for (const TiXmlElement* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
    const char* names[2] = {e->Attribute("link1"), e->Attribute("link2")};
    bool checked = true;
    for (int i = 0; i < 2; ++i) {
      const std::string field = std::string("disable_collisions link") + (i ? "2" : "1");
      if (!names[i]) throw InputError(path, (xacro ? 0 : e->Row()), field, "missing (a disable_collisions element names two links)");
      const int l = model.link_index(names[i]);
      if (l < 0) {
        throw InputError(path, (xacro ? 0 : e->Row()), field, "link " + excerpt(names[i]) + " is not in the URDF (an SRDF for another robot?)");
      }
      checked = checked && !model.links[static_cast<std::size_t>(l)].collision.empty();
    }
    if (!checked) continue;  // a link without collision geometry: nothing to leave out
    const char* reason = e->Attribute("reason");
    out.push_back({names[0], names[1], std::string("srdf: ") + (reason ? std::string(reason).substr(0, 40) : std::string("disabled"))});
  }
  return out;
}

}  // namespace cellplan
