#pragma once
// The schema of the files `radiosity solve` writes and `radiosity-view`
// reads: the solution (.vtp, one polygon per leaf element) and the links file
// (.links.vtp, one line per link). Every array name and field-data key is
// named here once; the writer and the viewer both include this header, which
// depends on nothing.
//
// Version 1 (the names below) carries no version key: a reader meeting a file
// without `schema_version` treats it as version 1. A later version that
// changes a name or a meaning writes field data `schema_version`.

namespace radiosity::schema {

inline constexpr int kVersion = 1;
inline constexpr char kVersionKey[] = "schema_version";

// ---- Solution file: cell data per leaf element ------------------------------
inline constexpr char kRadiosity[] = "radiosity";       ///< 3 × float32, W/m²
inline constexpr char kEmission[] = "emission";         ///< 3 × float32, W/m²
inline constexpr char kReflectance[] = "reflectance";   ///< 3 × float32
inline constexpr char kLevel[] = "level";               ///< int32, quadtree depth
inline constexpr char kPatchId[] = "patch_id";          ///< int32, input patch
inline constexpr char kPrimitiveId[] = "primitive_id";  ///< int32, scene primitive
inline constexpr char kElementId[] = "element_id";      ///< int32, solver element
// Point data: `radiosity` (kRadiosity, 3 × float32), crack-free vertex values.
// Field data:
/// 10 × float32: from (3), at (3), up (3), full angle in degrees (NFF).
inline constexpr char kCamera[] = "camera";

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
