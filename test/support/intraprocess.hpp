#pragma once
// Fast DDS delivers between participants of one process without any transport by default; tests
// and benchmarks of the transports switch that off before the first participant exists.
#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace glassfuse::test {

inline void switch_off_intraprocess_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

}  // namespace glassfuse::test
