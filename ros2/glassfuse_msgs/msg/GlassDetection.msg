# One pane found in a frame: this frame's confirmed speckle, or a pane of the map drawn into it.
uint8 SOURCE_SPECKLE=0
uint8 SOURCE_MAP=1

float32 u                               # speckle centre, pixels
float32 v
float32 depth                           # pane depth along the optical axis at the speckle, m
float32[3] normal                       # pane normal in the camera frame, unit, pointing at the camera
float32 plane_offset                    # d of the plane n . X = d, m
uint32 track_id                         # tracker id; the pane id when source = SOURCE_MAP
uint32 hits
sensor_msgs/RegionOfInterest region     # bounding box of the filled pixels
uint32 filled_pixels
float32 circularity
float32 empty_ratio
uint8 source                            # SOURCE_SPECKLE or SOURCE_MAP
