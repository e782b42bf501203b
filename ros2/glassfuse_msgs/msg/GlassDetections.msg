# What one fused frame found, stamped as the frame; published beside the fused depth and the mask.
std_msgs/Header header                  # the input frame's stamp and frame_id
uint64 seq                              # the input frame's sequence number (a gap is a lost frame)
bool sonar_used
float32 sonar_range                     # m; NaN when no sonar reading was used
uint32 processing_us
GlassDetection[] detections
