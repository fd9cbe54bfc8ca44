#include "io/export_wpml.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/export_common.h"
#include "io/zip_writer.h"

namespace vantage::io {
namespace {

constexpr const char* kNamespace = "http://www.dji.com/wpmz/1.0.6";

struct Route {
  std::vector<GeoWaypoint> points;  // exported waypoints (no Land)
  double speed_mps = 1.0;
  double takeoff_security_height_m = 20.0;
  double distance_m = 0.0;
  double duration_s = 0.0;
};

Route route(const mission::MissionPlan& plan) {
  Route r;
  for (const GeoWaypoint& g : geoWaypoints(plan)) {
    if (g.source->kind == mission::WaypointKind::Land) continue;
    r.points.push_back(g);
  }
  if (r.points.empty()) throw InputError("mission plan: has no waypoints to export to DJI WPML");
  // WPML speeds are (0, 15] m/s; heights of the first leg at least 1.2 m.
  r.speed_mps = std::clamp(plan.cruise_speed_mps, 0.1, 15.0);
  r.takeoff_security_height_m = std::clamp(r.points.front().relative_altitude_m, 1.2, 1500.0);
  r.distance_m = r.points.back().source->distance_m;
  r.duration_s = r.points.back().source->eta_s;
  return r;
}

std::string num(double v, int decimals) {
  std::string s = formatFixed(v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

void missionConfig(std::ostringstream& out, const Route& r) {
  out << "    <wpml:missionConfig>\n"
      << "      <wpml:flyToWaylineMode>safely</wpml:flyToWaylineMode>\n"
      << "      <wpml:finishAction>goHome</wpml:finishAction>\n"
      << "      <wpml:exitOnRCLost>executeLostAction</wpml:exitOnRCLost>\n"
      << "      <wpml:executeRCLostAction>goBack</wpml:executeRCLostAction>\n"
      << "      <wpml:takeOffSecurityHeight>" << num(r.takeoff_security_height_m, 2)
      << "</wpml:takeOffSecurityHeight>\n"
      << "      <wpml:globalTransitionalSpeed>" << num(r.speed_mps, 2)
      << "</wpml:globalTransitionalSpeed>\n"
      << "      <wpml:droneInfo>\n"
      << "        <wpml:droneEnumValue>77</wpml:droneEnumValue>\n"
      << "        <wpml:droneSubEnumValue>0</wpml:droneSubEnumValue>\n"
      << "      </wpml:droneInfo>\n"
      << "      <wpml:payloadInfo>\n"
      << "        <wpml:payloadEnumValue>66</wpml:payloadEnumValue>\n"
      << "        <wpml:payloadSubEnumValue>0</wpml:payloadSubEnumValue>\n"
      << "        <wpml:payloadPositionIndex>0</wpml:payloadPositionIndex>\n"
      << "      </wpml:payloadInfo>\n"
      << "    </wpml:missionConfig>\n";
}

void header(std::ostringstream& out) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:wpml=\"" << kNamespace << "\">\n"
      << "  <Document>\n";
}

// A Placemark opened with its position and, as an XML comment (DJI's schema has no element for
// it), the waypoint's predicted timing.
void point(std::ostringstream& out, const GeoWaypoint& g) {
  const mission::Waypoint& w = *g.source;
  out << "      <Placemark>\n"
      << "        <!-- vantage: " << waypointKindName(w.kind) << ", eta_s " << formatFixed(w.eta_s, 3)
      << ", time_home_s " << formatFixed(w.time_home_s, 3) << ", margin_s " << formatFixed(w.margin_s, 3)
      << " -->\n"
      << "        <Point>\n"
      << "          <coordinates>\n"
      << "            " << formatFixed(g.geo.longitude_deg, 12) << ","
      << formatFixed(g.geo.latitude_deg, 12) << "\n"
      << "          </coordinates>\n"
      << "        </Point>\n";
}

void headingParam(std::ostringstream& out, const GeoWaypoint& g, bool waylines) {
  out << "        <wpml:waypointHeadingParam>\n"
      << "          <wpml:waypointHeadingMode>smoothTransition</wpml:waypointHeadingMode>\n"
      << "          <wpml:waypointHeadingAngle>"
      << num(g.heading_deg > 180.0 ? g.heading_deg - 360.0 : g.heading_deg, 3) << "</wpml:waypointHeadingAngle>\n"
      << "          <wpml:waypointPoiPoint>0.000000,0.000000,0.000000</wpml:waypointPoiPoint>\n";
  if (waylines) out << "          <wpml:waypointHeadingAngleEnable>1</wpml:waypointHeadingAngleEnable>\n";
  out << "          <wpml:waypointHeadingPoiIndex>0</wpml:waypointHeadingPoiIndex>\n"
      << "        </wpml:waypointHeadingParam>\n";
}

void actionGroup(std::ostringstream& out, const GeoWaypoint& g, int index, int& group_id) {
  if (!(g.source->kind == mission::WaypointKind::View && g.source->trigger_camera)) return;
  out << "        <wpml:actionGroup>\n"
      << "          <wpml:actionGroupId>" << group_id++ << "</wpml:actionGroupId>\n"
      << "          <wpml:actionGroupStartIndex>" << index << "</wpml:actionGroupStartIndex>\n"
      << "          <wpml:actionGroupEndIndex>" << index << "</wpml:actionGroupEndIndex>\n"
      << "          <wpml:actionGroupMode>sequence</wpml:actionGroupMode>\n"
      << "          <wpml:actionTrigger>\n"
      << "            <wpml:actionTriggerType>reachPoint</wpml:actionTriggerType>\n"
      << "          </wpml:actionTrigger>\n"
      << "          <wpml:action>\n"
      << "            <wpml:actionId>0</wpml:actionId>\n"
      << "            <wpml:actionActuatorFunc>gimbalRotate</wpml:actionActuatorFunc>\n"
      << "            <wpml:actionActuatorFuncParam>\n"
      << "              <wpml:gimbalHeadingYawBase>aircraft</wpml:gimbalHeadingYawBase>\n"
      << "              <wpml:gimbalRotateMode>absoluteAngle</wpml:gimbalRotateMode>\n"
      << "              <wpml:gimbalPitchRotateEnable>1</wpml:gimbalPitchRotateEnable>\n"
      << "              <wpml:gimbalPitchRotateAngle>" << num(g.gimbal_pitch_deg, 3)
      << "</wpml:gimbalPitchRotateAngle>\n"
      << "              <wpml:gimbalRollRotateEnable>0</wpml:gimbalRollRotateEnable>\n"
      << "              <wpml:gimbalRollRotateAngle>0</wpml:gimbalRollRotateAngle>\n"
      << "              <wpml:gimbalYawRotateEnable>0</wpml:gimbalYawRotateEnable>\n"
      << "              <wpml:gimbalYawRotateAngle>0</wpml:gimbalYawRotateAngle>\n"
      << "              <wpml:gimbalRotateTimeEnable>0</wpml:gimbalRotateTimeEnable>\n"
      << "              <wpml:gimbalRotateTime>0</wpml:gimbalRotateTime>\n"
      << "              <wpml:payloadPositionIndex>0</wpml:payloadPositionIndex>\n"
      << "            </wpml:actionActuatorFuncParam>\n"
      << "          </wpml:action>\n"
      << "          <wpml:action>\n"
      << "            <wpml:actionId>1</wpml:actionId>\n"
      << "            <wpml:actionActuatorFunc>takePhoto</wpml:actionActuatorFunc>\n"
      << "            <wpml:actionActuatorFuncParam>\n"
      << "              <wpml:payloadPositionIndex>0</wpml:payloadPositionIndex>\n"
      << "              <wpml:useGlobalPayloadLensIndex>1</wpml:useGlobalPayloadLensIndex>\n"
      << "            </wpml:actionActuatorFuncParam>\n"
      << "          </wpml:action>\n"
      << "        </wpml:actionGroup>\n";
}

}  // namespace

std::string wpmlTemplateKml(const mission::MissionPlan& plan) {
  const Route r = route(plan);
  std::ostringstream out;
  header(out);
  out << "    <wpml:author>vantage</wpml:author>\n"
      << "    <wpml:createTime>0</wpml:createTime>\n"
      << "    <wpml:updateTime>0</wpml:updateTime>\n";
  missionConfig(out, r);
  out << "    <Folder>\n"
      << "      <wpml:templateType>waypoint</wpml:templateType>\n"
      << "      <wpml:templateId>0</wpml:templateId>\n"
      << "      <wpml:waylineCoordinateSysParam>\n"
      << "        <wpml:coordinateMode>WGS84</wpml:coordinateMode>\n"
      << "        <wpml:heightMode>relativeToStartPoint</wpml:heightMode>\n"
      << "        <wpml:positioningType>GPS</wpml:positioningType>\n"
      << "      </wpml:waylineCoordinateSysParam>\n"
      << "      <wpml:autoFlightSpeed>" << num(r.speed_mps, 2) << "</wpml:autoFlightSpeed>\n"
      << "      <wpml:globalHeight>" << num(r.points.front().relative_altitude_m, 3)
      << "</wpml:globalHeight>\n"
      << "      <wpml:caliFlightEnable>0</wpml:caliFlightEnable>\n"
      << "      <wpml:gimbalPitchMode>usePointSetting</wpml:gimbalPitchMode>\n"
      << "      <wpml:globalWaypointHeadingParam>\n"
      << "        <wpml:waypointHeadingMode>smoothTransition</wpml:waypointHeadingMode>\n"
      << "        <wpml:waypointHeadingAngle>0</wpml:waypointHeadingAngle>\n"
      << "        <wpml:waypointPoiPoint>0.000000,0.000000,0.000000</wpml:waypointPoiPoint>\n"
      << "        <wpml:waypointHeadingPoiIndex>0</wpml:waypointHeadingPoiIndex>\n"
      << "      </wpml:globalWaypointHeadingParam>\n"
      << "      <wpml:globalWaypointTurnMode>toPointAndStopWithDiscontinuityCurvature"
         "</wpml:globalWaypointTurnMode>\n"
      << "      <wpml:globalUseStraightLine>1</wpml:globalUseStraightLine>\n";
  int group_id = 0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const GeoWaypoint& g = r.points[i];
    const std::string h = num(g.relative_altitude_m, 3);
    point(out, g);
    out << "        <wpml:index>" << i << "</wpml:index>\n"
        << "        <wpml:ellipsoidHeight>" << h << "</wpml:ellipsoidHeight>\n"
        << "        <wpml:height>" << h << "</wpml:height>\n"
        << "        <wpml:useGlobalHeight>0</wpml:useGlobalHeight>\n"
        << "        <wpml:useGlobalSpeed>1</wpml:useGlobalSpeed>\n"
        << "        <wpml:useGlobalHeadingParam>0</wpml:useGlobalHeadingParam>\n";
    headingParam(out, g, false);
    out << "        <wpml:useGlobalTurnParam>1</wpml:useGlobalTurnParam>\n"
        << "        <wpml:useStraightLine>1</wpml:useStraightLine>\n"
        << "        <wpml:gimbalPitchAngle>" << num(g.gimbal_pitch_deg, 3)
        << "</wpml:gimbalPitchAngle>\n";
    actionGroup(out, g, static_cast<int>(i), group_id);
    out << "        <wpml:isRisky>0</wpml:isRisky>\n"
        << "      </Placemark>\n";
  }
  out << "      <wpml:payloadParam>\n"
      << "        <wpml:payloadPositionIndex>0</wpml:payloadPositionIndex>\n"
      << "        <wpml:meteringMode>average</wpml:meteringMode>\n"
      << "        <wpml:dewarpingEnable>0</wpml:dewarpingEnable>\n"
      << "        <wpml:returnMode>singleReturnStrongest</wpml:returnMode>\n"
      << "        <wpml:samplingRate>240000</wpml:samplingRate>\n"
      << "        <wpml:scanningMode>nonRepetitive</wpml:scanningMode>\n"
      << "        <wpml:modelColoringEnable>0</wpml:modelColoringEnable>\n"
      << "      </wpml:payloadParam>\n"
      << "    </Folder>\n"
      << "  </Document>\n"
      << "</kml>\n";
  return out.str();
}

std::string wpmlWaylines(const mission::MissionPlan& plan) {
  const Route r = route(plan);
  std::ostringstream out;
  header(out);
  missionConfig(out, r);
  out << "    <Folder>\n"
      << "      <wpml:templateId>0</wpml:templateId>\n"
      << "      <wpml:executeHeightMode>relativeToStartPoint</wpml:executeHeightMode>\n"
      << "      <wpml:waylineId>0</wpml:waylineId>\n"
      << "      <wpml:distance>" << num(r.distance_m, 3) << "</wpml:distance>\n"
      << "      <wpml:duration>" << num(r.duration_s, 3) << "</wpml:duration>\n"
      << "      <wpml:autoFlightSpeed>" << num(r.speed_mps, 2) << "</wpml:autoFlightSpeed>\n";
  int group_id = 0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const GeoWaypoint& g = r.points[i];
    point(out, g);
    out << "        <wpml:index>" << i << "</wpml:index>\n"
        << "        <wpml:executeHeight>" << num(g.relative_altitude_m, 3)
        << "</wpml:executeHeight>\n"
        << "        <wpml:waypointSpeed>" << num(r.speed_mps, 2) << "</wpml:waypointSpeed>\n";
    headingParam(out, g, true);
    out << "        <wpml:waypointTurnParam>\n"
        << "          <wpml:waypointTurnMode>toPointAndStopWithDiscontinuityCurvature"
           "</wpml:waypointTurnMode>\n"
        << "          <wpml:waypointTurnDampingDist>0</wpml:waypointTurnDampingDist>\n"
        << "        </wpml:waypointTurnParam>\n"
        << "        <wpml:useStraightLine>1</wpml:useStraightLine>\n";
    actionGroup(out, g, static_cast<int>(i), group_id);
    out << "        <wpml:waypointGimbalHeadingParam>\n"
        << "          <wpml:waypointGimbalPitchAngle>" << num(g.gimbal_pitch_deg, 3)
        << "</wpml:waypointGimbalPitchAngle>\n"
        << "          <wpml:waypointGimbalYawAngle>0</wpml:waypointGimbalYawAngle>\n"
        << "        </wpml:waypointGimbalHeadingParam>\n"
        << "        <wpml:isRisky>0</wpml:isRisky>\n"
        << "        <wpml:waypointWorkType>0</wpml:waypointWorkType>\n"
        << "      </Placemark>\n";
  }
  out << "    </Folder>\n"
      << "  </Document>\n"
      << "</kml>\n";
  return out.str();
}

std::string wpmlKmz(const mission::MissionPlan& plan) {
  return zipStored({{"wpmz/template.kml", wpmlTemplateKml(plan)},
                    {"wpmz/waylines.wpml", wpmlWaylines(plan)}});
}

void writeWpmlKmz(const mission::MissionPlan& plan, const std::string& path) {
  writeFileAtomic(path, wpmlKmz(plan));
}

}  // namespace vantage::io
