// The interface between the C++ passes and the shaders, read by both languages: GLSL includes
// this file, and C++ includes it through engine/gl/include/atmoglobe/gl/bindings.hpp. Each
// texture unit, uniform-block binding point and shared constant is defined here once. Only
// `#define NAME integer` lines and comments, so that the file means the same in both.

// Uniform blocks.
#define ATMO_BLOCK_CAMERA 0  // CameraBlock (common_camera.glsl, frame::CameraBlock)
#define ATMO_BLOCK_VOLUME 1  // VolumeBlock (common_volume.glsl, volume::RayCaster)

// The ray caster (volume_raycast.frag; the Cartesian baseline uses the same units).
#define ATMO_RAYCAST_ENTRY 0
#define ATMO_RAYCAST_EXIT 1
#define ATMO_RAYCAST_SURFACE 2
#define ATMO_RAYCAST_VOLUME 3
#define ATMO_RAYCAST_TRANSFER 5
#define ATMO_RAYCAST_VOLUME_NEXT 6
#define ATMO_RAYCAST_AXIS_LOOKUP_X 7  // and Y, Z at the next two units
#define ATMO_RAYCAST_SURFACE_COLOR 10
#define ATMO_RAYCAST_PREINTEGRATED 11
#define ATMO_RAYCAST_LEVEL_HEIGHTS 12
#define ATMO_RAYCAST_NEAREST_VISIBLE 13
#define ATMO_RAYCAST_LON_FACES 14
#define ATMO_RAYCAST_LAT_FACES 15
// The validity boxes of both steps (volume::VolumeTexture). Unit 16 is beyond the 16 units a
// stage GL promises; gl::Device::create refuses a driver with fewer than ATMO_TEXTURE_UNITS
// (every GL 4.5 driver this project met has 32).
#define ATMO_RAYCAST_VALIDITY 4
#define ATMO_RAYCAST_VALIDITY_NEXT 16
// A paged volume's page atlases, current and next step (volume::BrickPool); its pool is bound
// at ATMO_RAYCAST_VOLUME and its validity at ATMO_RAYCAST_VALIDITY.
#define ATMO_RAYCAST_PAGES 17
#define ATMO_RAYCAST_PAGES_NEXT 18
// Column levels (COLUMNS, volume::VolumeTexture): each step's node heights, the levels' spans
// over the columns of both steps, and the first guess of a point's level from its share of
// the column.
#define ATMO_RAYCAST_HEIGHTS 19
#define ATMO_RAYCAST_HEIGHTS_NEXT 20
#define ATMO_RAYCAST_LEVEL_SPANS 21
#define ATMO_RAYCAST_LEVEL_SHARES 22
// Translucent surfaces peeled nearest first (frame::TranslucentLayers): each layer's
// premultiplied colour and its distance from the camera (sampler2DArray, a layer each).
#define ATMO_RAYCAST_LAYER_COLOR 23
#define ATMO_RAYCAST_LAYER_DISTANCE 24
#define ATMO_TEXTURE_UNITS 25
// A peel pass (common_peel.glsl): the opaque surfaces' positions and the previous peel's depth.
#define ATMO_PEEL_OPAQUE 23
#define ATMO_PEEL_PREVIOUS 24
// The slice pass (volume_slice.frag) uses the volume's units, its own transfer function in
// the ray cast's (GL promises 16 units a stage: 0..15).
#define ATMO_SLICE_TRANSFER 5
#define ATMO_SLICE_GROUND 0  // a slice above ground's ground heights (the entry unit's)

// The present pass (scene_present.frag).
#define ATMO_PRESENT_COLOR 0
#define ATMO_PRESENT_VOLUME 2
#define ATMO_PRESENT_VOLUME_STATS 3
#define ATMO_PRESENT_POSITION 4  // UPSAMPLE: the G-buffer's positions, for the depth test
#define ATMO_PRESENT_LAYER_COLOR 5  // LAYERS: the translucent layers' colours, nearest first
#define ATMO_PRESENT_LAYER_DISTANCE 6  // and their distances (with ATMO_PRESENT_POSITION's surface)

// The label pass (overlay_labels.*).
#define ATMO_LABELS_ATLAS 0
#define ATMO_LABELS_SURFACE 1
#define ATMO_LABELS_VOLUME 2

// The terrain pass (globe_terrain.frag).
#define ATMO_TERRAIN_IMAGERY 0
#define ATMO_TERRAIN_TILE_IMAGERY 6  // the tile's own imagery (globe::ImageryTiles)

// The model pass (model.frag).
#define ATMO_MODEL_BASE_COLOR 0
// A 2D field over the ground (common_field.glsl, globe::FieldLayer), in the terrain and sphere
// passes: its two steps' values, its axes' index tables and its colours.
#define ATMO_FIELD_VALUES 1
#define ATMO_FIELD_VALUES_NEXT 2
#define ATMO_FIELD_LON 3
#define ATMO_FIELD_LAT 4
#define ATMO_FIELD_COLOURS 5

// Isosurface shading: colour · (ambient + (1 − ambient)·|n·d|), ambient in percent
// (volume::kIsoAmbient).
#define ATMO_ISO_AMBIENT_PERCENT 30

// Cells per brick column side of empty-space skipping (volume::kBrickSize).
#define ATMO_BRICK_SIZE 8
// Cells per side of a paged volume's brick (volume::kPageCells); its points are one more.
#define ATMO_PAGE_CELLS 32
