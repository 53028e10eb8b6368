#pragma once
// The schema of the files `radiosity solve` writes and `radiosity-view`
// reads: the solution (.vtp, one polygon per leaf element) and the links file
// (.links.vtp, one line per link). Every array name and field-data key is
// named here once; the writer and the viewer both include this header, which
// depends on nothing.
//
// Version 1 carried no version key: a reader meeting a file without
// `schema_version` treats it as version 1. Version 2 writes field data
// `schema_version` = 2 and adds, without renaming or changing any array of
// version 1: irradiance, luminance, display_luminance (the active scalars),
// area, surface_id and material_id with their name tables, component names
// R, G, B on the colour arrays, and the units and exposure as field data. A
// reader of version 2 therefore reads version 1 files as they are and refuses
// versions above kVersion.

namespace radiosity::schema {

inline constexpr int kVersion = 2;
/// Field data, int32, one value: the schema version (absent: version 1).
inline constexpr char kVersionKey[] = "schema_version";

// ---- Solution file: cell data per leaf element ------------------------------
// Radiosity, emission and irradiance carry the unit of the scene's emission
// values (MTL Ke, NFF), taken as W/m^2; lengths are the scene's own unit.
inline constexpr char kRadiosity[] = "radiosity";      ///< 3 × float32, W/m², R G B
inline constexpr char kEmission[] = "emission";        ///< 3 × float32, W/m², R G B
inline constexpr char kReflectance[] = "reflectance";  ///< 3 × float32, R G B
inline constexpr char kIrradiance[] = "irradiance";  ///< 3 × float32, W/m², R G B (v2)
/// float32, W/m²: Rec. 709 luminance of the radiosity (v2).
inline constexpr char kLuminance[] = "luminance";
/// float32 in [0, 1]: luminance × field data `exposure`, clamped; the active
/// scalars of the cell and point data, so that a first view shows the
/// solution as the picture does (v2).
inline constexpr char kDisplayLuminance[] = "display_luminance";
inline constexpr char kArea[] = "area";                 ///< float32, scene unit² (v2)
inline constexpr char kLevel[] = "level";               ///< int32, quadtree depth
inline constexpr char kPatchId[] = "patch_id";          ///< int32, input patch
inline constexpr char kPrimitiveId[] = "primitive_id";  ///< int32, scene primitive
inline constexpr char kElementId[] = "element_id";      ///< int32, solver element
/// int32: index into field data kSurfaceNames, −1 for a primitive without an
/// OBJ object or group name (v2).
inline constexpr char kSurfaceId[] = "surface_id";
/// int32: index into field data kMaterialNames (v2).
inline constexpr char kMaterialId[] = "material_id";
// Point data: `radiosity` (kRadiosity, 3 × float32) and, in v2, kLuminance
// and kDisplayLuminance of the vertex values (radiosity/leaf_mesh.h).
// Field data:
/// 10 × float32: from (3), at (3), up (3), full angle in degrees (NFF).
inline constexpr char kCamera[] = "camera";
/// Strings, one per surface id: the OBJ object name, else the group name (v2).
inline constexpr char kSurfaceNames[] = "surface_names";
/// Strings, one per material id: the scene's material names (v2).
inline constexpr char kMaterialNames[] = "material_names";
/// Strings, 2 components per tuple: an array name and its unit (v2).
inline constexpr char kUnits[] = "units";
/// float64, one value, 1/(W/m²): the exposure of radiosity/exposure.h (v2).
inline constexpr char kExposure[] = "exposure";
/// Component names of the 3-component colour arrays.
inline constexpr const char* kComponentNames[3] = {"R", "G", "B"};
/// The unit strings written to kUnits.
inline constexpr char kUnitRadiometric[] = "W/m^2";
inline constexpr char kUnitArea[] = "scene_unit^2";
inline constexpr char kUnitNone[] = "1";

// ---- Links file: cell data per link -----------------------------------------
inline constexpr char kFormFactor[] = "form_factor";            ///< float32, unoccluded
inline constexpr char kVisibility[] = "visibility";             ///< float32, in [0, 1]
inline constexpr char kSourceElement[] = "source_element";      ///< int32
inline constexpr char kReceiverElement[] = "receiver_element";  ///< int32
/// 12 × float32: the element's corners, a triangle's fourth corner NaN.
inline constexpr char kSourcePolygon[] = "source_polygon";
inline constexpr char kReceiverPolygon[] = "receiver_polygon";  ///< as kSourcePolygon
/// int64 / int32: the link's range in the detail arrays below (links file
/// written with details only).
inline constexpr char kDetailFirst[] = "oracle_first";
inline constexpr char kDetailCount[] = "oracle_count";
// Field data:
inline constexpr char kVisibilityMethod[] = "visibility_method";  ///< one string
/// int32 per element id: its parent element, −1 for a patch's root.
inline constexpr char kElementParent[] = "element_parent";
// Oracle details (lcts::OracleDetail): an oracle reports cells or primitives,
// so a file holds one of the two groups and the ranges index that group.
// (Version 1 spells them after the oracles that first wrote them.)
/// 6 × float32: xmin, ymin, zmin, xmax, ymax, zmax of a kd cell.
inline constexpr char kDetailCellBoxes[] = "hlcts_cells";
/// 2 × int32: the kd node, the last leaf of a unified run of empty leaves.
inline constexpr char kDetailCellNodes[] = "hlcts_node";
/// uint8: lcts::DetailCellKind (0 interior, 1 leaf with primitives, 2 empty).
inline constexpr char kDetailCellKinds[] = "hlcts_kind";
inline constexpr char kDetailPrimitives[] = "shaft_candidates";  ///< int32 primitive ids
/// uint8: lcts::DetailPrimitiveRole (0 blocker, 1 boundary).
inline constexpr char kDetailPrimitiveRoles[] = "shaft_boundary";

}  // namespace radiosity::schema
