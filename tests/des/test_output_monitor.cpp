// RUN_NAME_monitor.csv: header and rows, columns added by name, restart continuation.
#include "des/io/monitor_csv.h"
#include "output_test_support.h"

using namespace tribofix;
using tribofix::testing::output::read_file;
using tribofix::testing::output::ScratchDir;
namespace fs = std::filesystem;

namespace {

class Monitor : public ScratchDir {
 protected:
  fs::path file() const { return des::io::MonitorCsv::path_for(dir_, "RUN"); }
};

TEST_F(Monitor, HeaderAndRowsWithProvidersAndPerRowValues) {
  des::io::MonitorCsv monitor(file());
  EXPECT_EQ(file().filename(), "RUN_monitor.csv");
  monitor.add_dem_columns();
  double charge = 1.5e-12;
  monitor.add_column("mean_charge", [&] { return charge; });
  EXPECT_EQ(monitor.start(false), 0u);
  monitor.set("particles", 1000);
  monitor.set("kinetic_energy", 0.1 + 0.2);
  monitor.set("contacts", 12);
  monitor.write_row(0.0);
  charge = -2.0;
  monitor.set("particles", 999);
  monitor.set("escapes", 1);
  monitor.write_row(0.01);  // values not set again are empty
  EXPECT_EQ(read_file(file()),
            "time,particles,kinetic_energy,max_overlap_over_diameter,contacts,escapes,mean_charge\n"
            "0,1000,0.30000000000000004,,12,,1.5000000000000001e-12\n"
            "0.01,999,,,,1,-2\n");
  EXPECT_THROW(monitor.set("nope", 1.0), std::invalid_argument);
  EXPECT_THROW(monitor.add_column("late"), std::logic_error);
}

TEST_F(Monitor, BadOrDuplicateColumnNamesAreRefused) {
  des::io::MonitorCsv monitor(file());
  monitor.add_column("a");
  EXPECT_THROW(monitor.add_column("a"), std::invalid_argument);
  EXPECT_THROW(monitor.add_column("time"), std::invalid_argument);
  EXPECT_THROW(monitor.add_column("b,c"), std::invalid_argument);
}

TEST_F(Monitor, NewRunNeverOverwrites) {
  {
    des::io::MonitorCsv monitor(file());
    monitor.start(false);
    monitor.write_row(0.0);
  }
  const std::string before = read_file(file());
  des::io::MonitorCsv again(file());
  EXPECT_THROW(again.start(false), std::runtime_error);
  EXPECT_EQ(read_file(file()), before);
}

TEST_F(Monitor, RestartKeepsEarlierRowsAndAppends) {
  {
    des::io::MonitorCsv monitor(file());
    monitor.add_column("particles");
    monitor.start(false);
    for (int k = 0; k <= 4; ++k) {
      monitor.set("particles", 10 + k);
      monitor.write_row(0.1 * k);
    }
  }
  {
    std::ofstream cut(file(), std::ios::app);
    cut << "0.5,1";  // a row cut short by a crash
  }
  des::io::MonitorCsv resumed(file());
  resumed.add_column("particles");
  resumed.add_column("mean_charge");  // a module selected on the continued run
  EXPECT_EQ(resumed.start(true, 0.2), 2u);  // rows at 0.3 and 0.4 came after the restart at 0.2
  resumed.set("particles", 99);
  resumed.set("mean_charge", 7);
  resumed.write_row(0.3);
  EXPECT_EQ(read_file(file()),
            "time,particles,mean_charge\n"
            "0,10,\n"
            "0.10000000000000001,11,\n"
            "0.20000000000000001,12,\n"
            "0.29999999999999999,99,7\n");
}

TEST_F(Monitor, RestartThatWouldLoseAColumnIsRefused) {
  {
    des::io::MonitorCsv monitor(file());
    monitor.add_column("mean_charge");
    monitor.start(false);
    monitor.write_row(0.0);
  }
  const std::string before = read_file(file());
  des::io::MonitorCsv resumed(file());
  try {
    resumed.start(true, 1.0);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the column 'mean_charge'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(file()), before);
}

TEST_F(Monitor, RestartWithoutAFileStartsOne) {
  des::io::MonitorCsv monitor(file());
  monitor.add_column("particles");
  EXPECT_EQ(monitor.start(true, 5.0), 0u);
  monitor.write_row(5.0);
  EXPECT_EQ(read_file(file()), "time,particles\n5,\n");
}

}  // namespace
