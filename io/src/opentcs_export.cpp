// Writing an agvsim layout as an openTCS plant model (model 6.0.0 or 7.0.0,
// valid against openTCS's model-6.0.0.xsd / model-7.0.0.xsd), so that
// importing it gives the same graph (and traffic zones) back
// (docs/formats.md, "openTCS plant models": "Export").
#include "agvsim/io/opentcs_io.hpp"

#include <pugixml.hpp>

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <sstream>
#include <unordered_set>

namespace agvsim {
namespace {

// openTCS stores positions and lengths in whole millimetres, speeds in mm/s.
long long millimetres(double metres) { return std::llround(metres * 1000.0); }

void set(pugi::xml_node element, const char* name, std::string_view value) {
  element.append_attribute(name).set_value(std::string(value).c_str());
}
void set(pugi::xml_node element, const char* name, long long value) { element.append_attribute(name).set_value(value); }

void add_property(pugi::xml_node element, const char* name, std::string_view value) {
  auto property = element.append_child("property");
  set(property, "name", name);
  set(property, "value", value);
}

// One openTCS location type per agvsim kind served at a location. The
// operations are those of the openTCS demo plant ("Load cargo", "Unload
// cargo") and of its loopback driver's recharge ("CHARGE"), so an openTCS
// kernel can order them; agvsim:kind says which agvsim kind it is.
struct KindType {
  NodeKind kind;
  const char* name;
  std::vector<const char*> operations;
  const char* representation;
};

const std::vector<KindType>& kind_types() {
  static const std::vector<KindType> types = {
      {NodeKind::rack, "agvsim rack", {"Load cargo", "Unload cargo"}, "LOAD_TRANSFER_GENERIC"},
      {NodeKind::door, "agvsim door", {"Load cargo", "Unload cargo"}, "LOAD_TRANSFER_ALT_1"},
      {NodeKind::charger, "agvsim charger", {"CHARGE"}, "RECHARGE_GENERIC"},
      {NodeKind::repair, "agvsim repair", {"Repair"}, "WORKING_GENERIC"},
  };
  return types;
}

const KindType* type_of(NodeKind kind) {
  for (const auto& type : kind_types()) {
    if (type.kind == kind) return &type;
  }
  return nullptr;
}

// Aliases of nodes of kinds no location type stands for (a park spot named
// "Home") are locations of this type, without operations.
constexpr const char* kAliasType = "agvsim alias";

class ModelWriter {
 public:
  ModelWriter(const Layout& layout, const OpenTcsExportOptions& options)
      : layout_(layout), zones_(options.zones), v6_(options.version == OpenTcsVersion::v6_0_0) {
    check_zones(layout, zones_);
    auto declaration = document_.append_child(pugi::node_declaration);
    set(declaration, "version", "1.0");
    set(declaration, "encoding", "UTF-8");
    set(declaration, "standalone", "yes");
    model_ = document_.append_child("model");
    set(model_, "version", to_string(options.version));
    set(model_, "name", options.model_name);
    for (const auto& node : layout.nodes()) {
      names_.insert(node.id);
      names_.insert(node.aliases.begin(), node.aliases.end());
    }
  }

  std::string write() {
    const auto path_names = name_paths();
    outgoing_.assign(layout_.node_count(), {});
    for (AisleIndex a = 0; a < layout_.aisle_count(); ++a) outgoing_[layout_.aisle(a).from].push_back(a);
    for (NodeIndex n = 0; n < layout_.node_count(); ++n) add_point(n, path_names);
    for (AisleIndex a = 0; a < layout_.aisle_count(); ++a) add_path(a, path_names[a]);
    add_locations();
    add_blocks(path_names);
    add_visual_layout();
    std::ostringstream out;
    document_.save(out, "    ", pugi::format_default, pugi::encoding_utf8);
    return out.str();
  }

 private:
  std::string unique_name(const std::string& wanted) {
    std::string name = wanted;
    for (int copy = 2; names_.contains(name); ++copy) name = fmt::format("{} ({})", wanted, copy);
    names_.insert(name);
    return name;
  }

  // openTCS names a path "<source> --- <destination>".
  std::vector<std::string> name_paths() {
    std::vector<std::string> names;
    for (const auto& aisle : layout_.aisles()) {
      names.push_back(unique_name(fmt::format("{} --- {}", layout_.node(aisle.from).id, layout_.node(aisle.to).id)));
    }
    return names;
  }

  void add_position(pugi::xml_node element, Point position) {
    set(element, "positionX", millimetres(position.x_m));
    set(element, "positionY", millimetres(position.y_m));
    set(element, "positionZ", 0);
  }

  // Layout elements only draw the model; 6.0.0 repeats the position there.
  void add_drawing(pugi::xml_node element, const char* name, Point position, const char* representation = nullptr) {
    auto drawing = element.append_child(name);
    if (v6_) {
      set(drawing, "positionX", millimetres(position.x_m));
      set(drawing, "positionY", millimetres(position.y_m));
    }
    set(drawing, "labelOffsetX", -10);
    set(drawing, "labelOffsetY", -20);
    if (representation != nullptr) set(drawing, "locationRepresentation", representation);
    set(drawing, "layerId", 0);
  }

  void add_point(NodeIndex n, const std::vector<std::string>& path_names) {
    const Node& node = layout_.node(n);
    auto point = model_.append_child("point");
    set(point, "name", node.id);
    add_position(point, node.position);
    set(point, "type", node.kind == NodeKind::park ? "PARK_POSITION" : "HALT_POSITION");
    // agvsim knows no vehicle sizes: a 1 m cube, as openTCS's default.
    auto box = point.append_child("maxVehicleBoundingBox");
    for (const char* side : {"length", "width", "height"}) set(box, side, 1000);
    set(box, "referenceOffsetX", 0);
    set(box, "referenceOffsetY", 0);
    for (const AisleIndex a : outgoing_[n]) set(point.append_child("outgoingPath"), "name", path_names[a]);
    // HALT_POSITION reads back as a halt and PARK_POSITION as a park; every
    // other kind is written out.
    if (node.kind != NodeKind::halt && node.kind != NodeKind::park) add_property(point, kOpenTcsKindProperty, to_string(node.kind));
    add_drawing(point, "pointLayout", node.position);
  }

  void add_path(AisleIndex a, const std::string& name) {
    const Aisle& aisle = layout_.aisle(a);
    auto path = model_.append_child("path");
    set(path, "name", name);
    set(path, "sourcePoint", layout_.node(aisle.from).id);
    set(path, "destinationPoint", layout_.node(aisle.to).id);
    set(path, "length", std::max(1LL, millimetres(aisle.length_m)));
    const bool unlimited = !std::isfinite(aisle.max_speed_mps);
    const long long velocity_mmps =
        unlimited ? kOpenTcsUnlimitedVelocity_mmps : std::max(1LL, millimetres(aisle.max_speed_mps));
    set(path, "maxVelocity", velocity_mmps);
    set(path, "maxReverseVelocity", aisle.direction == AisleDirection::both ? velocity_mmps : 0);
    set(path, "locked", "false");
    if (unlimited) add_property(path, kOpenTcsSpeedProperty, "none");
    if (aisle.lanes > 1) add_property(path, kOpenTcsLanesProperty, std::to_string(aisle.lanes));
    auto drawing = path.append_child("pathLayout");
    set(drawing, "connectionType", "DIRECT");
    set(drawing, "layerId", 0);
  }

  struct LocationDraft {
    std::string name;
    const char* type = kAliasType;
    std::vector<NodeIndex> points;
    bool alias = false;
  };

  // A location per rack, door, charger and repair node (an openTCS
  // transport order goes to a location, not a point) and one per alias,
  // linked to every node carrying it.
  void add_locations() {
    std::vector<LocationDraft> locations;
    for (NodeIndex n = 0; n < layout_.node_count(); ++n) {
      if (const auto* type = type_of(layout_.node(n).kind)) {
        locations.push_back({unique_name("Location " + layout_.node(n).id), type->name, {n}, false});
      }
    }
    std::map<std::string, std::size_t> alias_location;
    for (NodeIndex n = 0; n < layout_.node_count(); ++n) {
      for (const auto& alias : layout_.node(n).aliases) {
        const auto [it, added] = alias_location.emplace(alias, locations.size());
        if (added) {
          const auto* type = type_of(layout_.node(n).kind);
          locations.push_back({alias, type ? type->name : kAliasType, {}, true});
        }
        auto& location = locations[it->second];
        if (const auto* type = type_of(layout_.node(n).kind); type == nullptr || std::string_view(location.type) != type->name) {
          location.type = kAliasType;  // nodes of several kinds share the alias
        }
        location.points.push_back(n);
      }
    }
    std::unordered_set<std::string> used_types;
    for (const auto& location : locations) used_types.insert(location.type);
    for (const auto& type : kind_types()) {
      if (!used_types.contains(type.name)) continue;
      auto element = model_.append_child("locationType");
      set(element, "name", type.name);
      for (const char* operation : type.operations) set(element.append_child("allowedOperation"), "name", operation);
      add_property(element, kOpenTcsKindProperty, to_string(type.kind));
      set(element.append_child("locationTypeLayout"), "locationRepresentation", type.representation);
    }
    if (used_types.contains(kAliasType)) {
      auto element = model_.append_child("locationType");
      set(element, "name", kAliasType);
      set(element.append_child("locationTypeLayout"), "locationRepresentation", "NONE");
    }
    for (const auto& location : locations) {
      auto element = model_.append_child("location");
      const Point position = layout_.node(location.points.front()).position;
      set(element, "name", location.name);
      add_position(element, position);
      set(element, "type", location.type);
      set(element, "locked", "false");
      for (const NodeIndex n : location.points) set(element.append_child("link"), "point", layout_.node(n).id);
      if (!location.alias) add_property(element, kOpenTcsAliasProperty, "false");
      add_drawing(element, "locationLayout", position, "DEFAULT");
    }
  }

  // A zone's nodes and aisles are the points and paths written for them, so
  // the import's members (a point as its node, a path as its aisle) give
  // the same zone. openTCS names are unique across elements: a zone named
  // like a point gets a numbered name, as paths do.
  void add_blocks(const std::vector<std::string>& path_names) {
    for (const TrafficZone& zone : zones_) {
      auto block = model_.append_child("block");
      set(block, "name", unique_name(zone.id));
      const bool single = zone.rule == ZoneRule::single_vehicle;
      set(block, "type", single ? "SINGLE_VEHICLE_ONLY" : "SAME_DIRECTION_ONLY");
      for (const NodeIndex n : zone.nodes) set(block.append_child("member"), "name", layout_.node(n).id);
      for (const AisleIndex a : zone.aisles) set(block.append_child("member"), "name", path_names[a]);
      // The colours of openTCS's sample model: the editor draws a block with it.
      set(block.append_child("blockLayout"), "color", single ? "#33CC00" : "#3333FF");
    }
  }

  void add_visual_layout() {
    auto visual = model_.append_child("visualLayout");
    set(visual, "name", "VLayout");
    set(visual, "scaleX", "50.0");
    set(visual, "scaleY", "50.0");
    auto layer = visual.append_child("layer");
    set(layer, "id", 0);
    set(layer, "ordinal", 0);
    set(layer, "visible", "true");
    set(layer, "name", "Default layer");
    set(layer, "groupId", 0);
    auto group = visual.append_child("layerGroup");
    set(group, "id", 0);
    set(group, "name", "Default layer group");
    set(group, "visible", "true");
  }

  const Layout& layout_;
  const std::vector<TrafficZone>& zones_;
  bool v6_;
  pugi::xml_document document_;
  pugi::xml_node model_;
  std::unordered_set<std::string> names_;  // every name used: openTCS names are unique across elements
  std::vector<std::vector<AisleIndex>> outgoing_;  // [node] -> aisles written from it
};

}  // namespace

std::string_view to_string(OpenTcsVersion version) { return version == OpenTcsVersion::v6_0_0 ? "6.0.0" : "7.0.0"; }

std::string export_opentcs(const Layout& layout, const OpenTcsExportOptions& options) {
  return ModelWriter(layout, options).write();
}

}  // namespace agvsim
