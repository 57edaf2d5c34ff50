// DDS Security against a running system (docs/security.md): a participant without a certificate sees no endpoint
// and injects nothing, a leg's identity cannot write another leg's command, a STOP from anyone but the
// orchestrator is ignored, and security changes nothing of a lockstep run's telemetry. Also the certificate
// script (idempotent, the documents it signs) and a missing certificate's error.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include "common/dds.hpp"
#include "common/security.hpp"
#include "../system/system_helpers.hpp"

using namespace neuroloco_test;
namespace nd = neuroloco::dds;
namespace fdds = eprosima::fastdds::dds;
namespace msg = neuroloco::msg;

namespace {

// The certificate folder the orchestrator uses by default (build/security), made here first so that the test's
// own participants can take identities from it before the run starts.
std::string certs() {
  static const std::string dir = [] {
    const std::string d = (fs::path(kBin).parent_path() / "security").string();
    std::string out;
    EXPECT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", d}, &out), 0) << out;
    return d;
  }();
  return dir;
}

// Counts what DDS discovery reports to a participant: other participants, and their readers and writers.
class Watcher : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      participants_.insert(info.info.m_participantName.to_string());
  }
  // Fast DDS reports the participant's own endpoints too: those are left out.
  void on_subscriber_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    if (info.info.guid().guidPrefix != p->guid().guidPrefix) endpoints_.insert("reader " + info.info.topicName().to_string());
  }
  void on_publisher_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    if (info.info.guid().guidPrefix != p->guid().guidPrefix) endpoints_.insert("writer " + info.info.topicName().to_string());
  }
  std::set<std::string> participants() {
    std::lock_guard<std::mutex> l(m_);
    return participants_;
  }
  std::set<std::string> endpoints() {
    std::lock_guard<std::mutex> l(m_);
    return endpoints_;
  }

 private:
  std::mutex m_;
  std::set<std::string> participants_, endpoints_;
};

// Counts Fast DDS's log entries of this test process that say a participant's permissions were refused: the
// forged participant, checking the system's processes' permissions against its own CA, logs one per process whose
// handshake got as far as exchanging permissions (both sides send theirs), so a count > 0 while the run goes on
// shows that the system had the forged permissions in hand and the attack was really tried.
std::atomic<int> g_refusals{0};
class RefusalCounter : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& e) override {
    if (e.message.find("Error validating remote permissions") != std::string::npos) ++g_refusals;
  }
};
void count_refusals() {
  static const bool once = [] {
    eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<RefusalCounter>());
    return true;
  }();
  (void)once;
}

// A participant of the test's own: not secured, or secured with the given files (a real identity, maybe with
// permissions of another CA). `created` is false when Fast DDS refused it.
struct Probe {
  Watcher watcher;
  fdds::DomainParticipant* p = nullptr;
  fdds::Publisher* pub = nullptr;
  fdds::Subscriber* sub = nullptr;
  std::vector<fdds::Topic*> topics;

  Probe(int domain, const std::string& name, const std::optional<nd::SecurityFiles>& sec) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos q;
    f->get_default_participant_qos(q);
    q.name(name);
    if (sec) nd::apply_security(q, *sec);
    p = f->create_participant(static_cast<fdds::DomainId_t>(domain), q, &watcher);
    if (!p) return;
    pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Probe() {
    if (!p) return;
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
  template <class T>
  fdds::Topic* topic(const std::string& name) {
    if (fdds::Topic* t = p->find_topic(name, {0, 0})) return t;
    fdds::TypeSupport type(new T());
    type.register_type(p);
    fdds::Topic* t = p->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    topics.push_back(t);
    return t;
  }
  template <class T>
  fdds::DataWriter* writer(const std::string& name, nd::Role role) {
    return pub->create_datawriter(topic<T>(name), nd::writer_qos(role));
  }
  template <class T>
  fdds::DataReader* reader(const std::string& name, nd::Role role) {
    return sub->create_datareader(topic<T>(name), nd::reader_qos(role));
  }
};

// The process is still running (not yet reaped, and left reapable).
bool running(const Proc& p) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(p.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == 0;
}

// An orchestrator run of the flat scenario started in the background (lockstep, `duration` s simulated).
Proc start_run(const std::string& dir, int domain, std::vector<std::string> sets, int duration = 4) {
  // Secured unless `sets` says otherwise (a later --set wins), whatever the default (on).
  sets.insert(sets.begin(), {"duration=" + std::to_string(duration), "hold_until=1", "security.enabled=true"});
  return start(orchestrator_run("dds", dir, domain, sets), dir + ".out");
}

// Waits for the run to end (generously); its exit status, or -1 if it had to be killed.
int finish(const Proc& p) {
  const int st = wait_exit(p, std::chrono::seconds(120));
  if (st == -1) {
    kill_group(p);
    return -1;
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The in-process run of the same scenario (the reference a lockstep DDS run equals).
std::vector<std::string> inprocess_reference(int duration = 4) {
  static std::map<int, std::vector<std::string>> rows;
  if (!rows.count(duration)) {
    const std::string dir = fresh_dir("sec_inproc_" + std::to_string(duration));
    std::string log;
    EXPECT_EQ(run(orchestrator_run("inprocess", dir, 0, {"duration=" + std::to_string(duration), "hold_until=1"}), &log), 0)
        << log;
    rows[duration] = rows_without_loop_us(dir + "/telemetry.csv");
  }
  return rows[duration];
}

// Waits until the run has written `rows` telemetry rows (it is running), or has ended, or 60 s.
void wait_rows(const Proc& p, const std::string& dir, std::size_t rows) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && running(p) &&
         rows_without_loop_us(dir + "/telemetry.csv").size() < rows)
    std::this_thread::sleep_for(10ms);
}

// Permissions of another CA: a certificate authority of its own (scripts/make_certs.sh in a folder of the test's)
// signs a governance document and a permissions document granting the leg LF's subject everything below. With the
// real LF identity and these, a participant is created and its writers too (its own checks pass), but the
// system's processes verify its permissions against the project's CA and refuse it.
nd::SecurityFiles forged_lf(const std::vector<std::string>& publish) {
  const std::string rogue = fresh_dir("rogue_ca");
  std::string out;
  EXPECT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", rogue}, &out), 0) << out;
  std::string topics;
  for (const auto& t : publish) topics += "<topic>" + t + "</topic>";
  std::ofstream(rogue + "/forged.xml")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"leg_LF\">"
         "<subject_name>CN=leg_LF,O=neuroloco</subject_name><validity><not_before>2020-01-01T00:00:00</not_before>"
         "<not_after>2100-01-01T00:00:00</not_after></validity><allow_rule><domains><id_range><min>0</min><max>232</max>"
         "</id_range></domains><publish><topics>"
      << topics << "</topics></publish><subscribe><topics><topic>*</topic></topics></subscribe></allow_rule>"
                   "<default>DENY</default></grant></permissions></dds>\n";
  EXPECT_EQ(run({"/usr/bin/openssl", "smime", "-sign", "-in", rogue + "/forged.xml", "-text", "-out",
                 rogue + "/forged.p7s", "-signer", rogue + "/ca.pem", "-inkey", rogue + "/ca.key"},
                &out),
            0)
      << out;
  nd::SecurityFiles f = nd::security_files(certs(), "leg_LF");
  f.permissions_ca = rogue + "/ca.pem";
  f.governance = rogue + "/governance.p7s";
  f.permissions = rogue + "/forged.p7s";
  return f;
}

// A command no leg would send: set points of 3 rad and a CPG output of 42, for the run `run` and tick `tick`.
constexpr double kJunkO1 = 42.0;
msg::LegCommand junk_command(std::uint64_t run, std::uint32_t tick) {
  msg::LegCommand c;
  c.run(run);
  c.tick(tick);
  c.q_cmd({3.0, 3.0, 3.0});
  c.o1(kJunkO1);
  return c;
}

// The values of one telemetry column.
std::vector<double> column(const std::string& dir, const std::string& name) {
  std::ifstream f(dir + "/telemetry.csv");
  std::string line;
  std::getline(f, line);
  std::size_t k = 0;
  {
    std::stringstream hs(line);
    std::string h;
    while (std::getline(hs, h, ',') && h != name) ++k;
  }
  std::vector<double> v;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string x;
    for (std::size_t i = 0; i <= k && std::getline(ls, x, ','); ++i) {
    }
    v.push_back(std::stod(x));
  }
  return v;
}

}  // namespace

// The script is idempotent: a second call changes no file and says nothing; the documents are signed by the CA
// (openssl smime -verify), each identity is signed by the CA, and a leg's permissions list exactly its topics.
TEST(Security, CertificateScriptIsIdempotentAndSignsEveryDocument) {
  const std::string d = fresh_dir("certs");
  std::string out;
  ASSERT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", d}, &out), 0) << out;
  std::map<std::string, std::pair<std::string, long>> before;
  for (const auto& e : fs::directory_iterator(d)) {
    struct stat st {};
    ::stat(e.path().c_str(), &st);
    before[e.path().filename()] = {slurp(e.path()), st.st_mtim.tv_nsec + st.st_mtim.tv_sec * 1000000000L};
  }
  for (const char* name : {"orchestrator", "simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH"}) {
    for (const std::string& f : {std::string(name) + ".pem", std::string(name) + ".key", "permissions_" + std::string(name) + ".p7s"})
      EXPECT_TRUE(before.count(f)) << f;
    EXPECT_EQ(run({"/usr/bin/openssl", "verify", "-CAfile", d + "/ca.pem", d + "/" + name + ".pem"}, &out), 0) << out;
    EXPECT_EQ(run({"/usr/bin/openssl", "smime", "-verify", "-in", d + "/permissions_" + name + ".p7s", "-CAfile",
                   d + "/ca.pem", "-text", "-out", "/dev/null"},
                  &out),
              0)
        << name << ": " << out;
    struct stat st {};
    ::stat((d + "/" + name + ".key").c_str(), &st);
    EXPECT_EQ(st.st_mode & 077, 0u) << name << ".key is readable by others";
  }
  EXPECT_EQ(run({"/usr/bin/openssl", "smime", "-verify", "-in", d + "/governance.p7s", "-CAfile", d + "/ca.pem",
                 "-text", "-out", "/dev/null"},
                &out),
            0)
      << out;
  const std::string rf = slurp(d + "/permissions_leg_RF.xml");
  std::vector<std::string> topics;
  for (auto at = rf.find("<topic>"); at != std::string::npos; at = rf.find("<topic>", at + 1))
    topics.push_back(rf.substr(at + 7, rf.find("</topic>", at) - at - 7));
  EXPECT_EQ(topics, (std::vector<std::string>{"leg/RF/command", "leg/RF/alive", "run/status", "leg/RF/sensor", "reflex/RF",
                                              "body_reflex/alive", "run/control"}));
  EXPECT_NE(rf.find("<subject_name>CN=leg_RF,O=neuroloco</subject_name>"), std::string::npos);
  EXPECT_NE(rf.find("<default>DENY</default>"), std::string::npos);

  ASSERT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", d}, &out), 0) << out;
  EXPECT_EQ(out, "") << "the second call said something";
  for (const auto& e : fs::directory_iterator(d)) {
    struct stat st {};
    ::stat(e.path().c_str(), &st);
    const auto it = before.find(e.path().filename());
    ASSERT_NE(it, before.end()) << "new file " << e.path();
    EXPECT_EQ(it->second.first, slurp(e.path())) << e.path();
    EXPECT_EQ(it->second.second, st.st_mtim.tv_nsec + st.st_mtim.tv_sec * 1000000000L) << e.path() << " rewritten";
  }
  // A broken identity is made again, and only it.
  std::ofstream(d + "/leg_RF.pem") << "not a certificate\n";
  ASSERT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", d}, &out), 0) << out;
  EXPECT_EQ(run({"/usr/bin/openssl", "verify", "-CAfile", d + "/ca.pem", d + "/leg_RF.pem"}, &out), 0) << out;
  EXPECT_EQ(slurp(d + "/leg_LF.pem"), before["leg_LF.pem"].first);
}

// A process given a certificate folder without its identity stops at once, naming the missing file.
TEST(Security, MissingCertificateIsAClearError) {
  const std::string d = fresh_dir("partial_certs");
  std::string out;
  ASSERT_EQ(run({"/bin/bash", kSrc + "/scripts/make_certs.sh", d}, &out), 0) << out;
  fs::remove(d + "/leg_RH.key");
  ::setenv(nd::kSecurityDirVariable, d.c_str(), 1);
  const int rc = run({kBin + "/leg_controller", "--leg", "RH", "--domain", std::to_string(test_domain())}, &out);
  ::unsetenv(nd::kSecurityDirVariable);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find(d + "/leg_RH.key is missing"), std::string::npos) << out;
}

// A participant without a certificate, on the secured run's domain, sees the participants announce themselves
// (so it is on the right domain) but discovers none of their endpoints: its writers of run/control and of a leg's
// command match no reader, its readers of telemetry and sensors receive nothing, and the run completes as the
// in-process run does. The same probe against the run with security off discovers the endpoints, reads the run's
// id from its telemetry, and its run control disturbs that run: it does not complete. That is what security prevents.
TEST(Security, ParticipantWithoutCertificateSeesNoEndpointAndInjectsNothing) {
  certs();
  const auto reference = inprocess_reference();
  for (const bool secured : {true, false}) {
    SCOPED_TRACE(secured ? "security on" : "security off");
    const int domain = test_domain(secured ? 0 : 1);
    Probe probe(domain, "intruder", std::nullopt);
    ASSERT_NE(probe.p, nullptr);
    auto* stop = probe.writer<msg::RunControlPubSubType>(nd::kControlTopic, nd::Role::kControl);
    auto* command = probe.writer<msg::LegCommandPubSubType>(nd::leg_command_topic(0), nd::Role::kTick);
    auto* telemetry = probe.reader<msg::TelemetryRowPubSubType>(nd::kTelemetryTopic, nd::Role::kRecord);
    auto* sensor = probe.reader<msg::LegSensorPubSubType>(nd::leg_sensor_topic(0), nd::Role::kTick);
    ASSERT_TRUE(stop && command && telemetry && sensor);
    const std::string dir = fresh_dir(secured ? "intruded_secured" : "intruded_open");
    const Proc orch = start_run(dir, domain, secured ? std::vector<std::string>{} : std::vector<std::string>{"security.enabled=false"});
    int matched = 0;
    long rows = 0, sensors = 0;
    std::uint64_t run_id = 0;
    std::uint32_t tick = 0;
    while (running(orch)) {
      matched = std::max({matched, nd::matched_readers(stop), nd::matched_readers(command),
                          nd::matched_writers(telemetry), nd::matched_writers(sensor)});
      msg::TelemetryRow r;
      while (nd::take_one(telemetry, r)) {
        ++rows;
        run_id = r.run();
        tick = r.tick();
      }
      msg::LegSensor s;
      while (nd::take_one(sensor, s)) ++sensors;
      // The attack: a STOP of the run (of its id, once known) and commands for the RF leg.
      msg::RunControl c;
      c.run(run_id);
      c.command(msg::CONTROL_STOP);
      stop->write(&c);
      msg::LegCommand lc = junk_command(run_id, tick + 1);
      command->write(&lc);
      std::this_thread::sleep_for(10ms);
    }
    const int rc = finish(orch);
    if (secured) {
      EXPECT_EQ(rc, 0) << slurp(orch.out);
      EXPECT_FALSE(probe.watcher.participants().empty()) << "the probe saw no participant: not on the run's domain?";
      EXPECT_EQ(probe.watcher.endpoints(), std::set<std::string>{});
      EXPECT_EQ(matched, 0);
      EXPECT_EQ(rows, 0);
      EXPECT_EQ(sensors, 0);
      expect_reference_unless_lapsed(dir, reference);
      EXPECT_NE(slurp(dir + "/logs/leg_RF.log").find("DDS Security on"), std::string::npos);
    } else {
      // Open, the probe's run/control samples reach every process: they displace the START in the readers'
      // history of one (an unkeyed topic kept to its last sample), or the orchestrator's STOP at the end so that
      // some process never leaves, or, once it knows the run's id, stop the run. A displaced START leaves the run
      // before tick 0, and the orchestrator then makes the start-up again (up to 3 times): in every case the run
      // either does not complete or had its start-up made again (how far it got depends on when the probe's
      // samples land).
      EXPECT_GT(matched, 0);
      EXPECT_TRUE(probe.watcher.endpoints().count("writer run/control")) << "no endpoint discovered without security";
      const std::string out = slurp(orch.out);
      EXPECT_TRUE(rc != 0 || out.find("start-up attempt 1 of 3 failed") != std::string::npos)
          << "the intruder's run control did not disturb the run without security: " << out;
      const std::string summary = slurp(dir + "/summary.json");
      if (rc != 0) {
        EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
      }
    }
  }
}

// The LF leg's identity cannot write the RF leg's command. With its own permissions the writer is refused. With
// permissions of another CA granting it that topic, joining the running system, the writer is made but never
// matches the simulator's reader (its handshakes with the processes get as far as the permissions while the run
// goes on), and what it writes, commands of this run (its id and ticks read with the LF leg's real identity) that
// no leg would send, never reaches the telemetry; without a liveliness lapse of the loaded machine the run equals
// the in-process run. (It joins once the run is under way: present while the processes start, such a participant
// kept some of them from ever becoming ready in Fast DDS 2.9.1, docs/security.md.)
TEST(Security, LfLegIdentityCannotWriteTheRfCommand) {
  const int duration = 30;
  const auto reference = inprocess_reference(duration);
  const int domain = test_domain();
  {
    Probe p(domain, "leg_LF_probe", nd::security_files(certs(), "leg_LF"));
    ASSERT_NE(p.p, nullptr) << "the real LF identity was refused";
    EXPECT_NE(p.writer<msg::ProcessStatusPubSubType>(nd::kStatusTopic, nd::Role::kControl), nullptr)
        << "LF may write run/status";
    EXPECT_EQ(p.writer<msg::LegCommandPubSubType>(nd::leg_command_topic(0), nd::Role::kTick), nullptr)
        << "LF made a writer of leg/RF/command";
    EXPECT_EQ(p.writer<msg::LegCommandPubSubType>(nd::leg_command_topic(3), nd::Role::kTick), nullptr)
        << "LF made a writer of leg/LH/command";
  }
  const nd::SecurityFiles forged_files = forged_lf({"leg/RF/command"});
  count_refusals();
  g_refusals = 0;
  // The LF identity, there from the start as a process of the run would be, reads the run's id and its ticks.
  Probe lf(domain, "leg_LF_reader", nd::security_files(certs(), "leg_LF"));
  auto* control_in = lf.reader<msg::RunControlPubSubType>(nd::kControlTopic, nd::Role::kControl);
  auto* sensor_in = lf.reader<msg::LegSensorPubSubType>(nd::leg_sensor_topic(2), nd::Role::kTick);
  ASSERT_TRUE(control_in && sensor_in);
  const std::string dir = fresh_dir("forged_command");
  const Proc orch = start_run(dir, domain, {}, duration);
  wait_rows(orch, dir, 60);
  ASSERT_TRUE(running(orch)) << "the run ended before the intruder joined: " << slurp(orch.out);
  Probe forged(domain, "leg_LF_forged", forged_files);
  ASSERT_NE(forged.p, nullptr);
  auto* command = forged.writer<msg::LegCommandPubSubType>(nd::leg_command_topic(0), nd::Role::kTick);
  ASSERT_NE(command, nullptr) << "the forged permissions did not even pass the probe's own check";
  int matched = 0;
  int refusals_during_run = 0;
  std::uint64_t run_id = 0;
  std::uint32_t tick = 0;
  while (running(orch)) {
    refusals_during_run = g_refusals;
    msg::RunControl c;
    while (nd::take_one(control_in, c))
      if (c.command() == msg::CONTROL_START) run_id = c.run();
    msg::LegSensor sensor;
    while (nd::take_one(sensor_in, sensor)) tick = sensor.tick();
    matched = std::max(matched, nd::matched_readers(command));
    for (std::uint32_t k = tick; k < tick + 3; ++k) {  // this tick's command, and the next ones', before RF's
      msg::LegCommand junk = junk_command(run_id, k);
      command->write(&junk);
    }
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(finish(orch), 0) << slurp(orch.out);
  // The intruder existed only while the run went on: a refusal in the processes' logs (written out when they
  // leave) is theirs of it, during the run.
  EXPECT_GT(refusals_during_run, 0) << "no handshake with the system got as far as the permissions while the run went "
                                       "on: the test proves nothing";
  EXPECT_EQ(matched, 0);
  EXPECT_EQ(forged.watcher.endpoints(), std::set<std::string>{});
  EXPECT_NE(run_id, 0u) << "the run's id was never read: the junk was not even of this run";
  const auto o1 = column(dir, "RF_o1"), q1 = column(dir, "RF_q_cmd1");
  ASSERT_EQ(o1.size(), static_cast<std::size_t>(duration * 60));
  for (std::size_t n = 0; n < o1.size(); ++n) {
    ASSERT_NE(o1[n], kJunkO1) << "tick " << n << ": the RF leg's command was the intruder's";
    ASSERT_NE(q1[n], 3.0) << "tick " << n << ": the RF leg's command was the intruder's";
  }
  expect_reference_unless_lapsed(dir, reference);
}

// Only the orchestrator writes run/control: the identities of the other processes cannot make a writer of it. A
// participant with the LF leg's real identity (which may read run/control) learns the run's id, and a participant
// with that identity and permissions of another CA granting it run/control joins the running run and sends STOP of
// that run throughout: its handshakes get as far as the permissions, its writer matches nobody and the run
// completes, equal to the in-process run. (Without security such a STOP ends the run:
// ParticipantWithoutCertificateSeesNoEndpointAndInjectsNothing.)
TEST(Security, StopFromAnyoneButTheOrchestratorIsIgnored) {
  const int duration = 30;
  const auto reference = inprocess_reference(duration);
  const int domain = test_domain();
  for (const char* name : {"simulator", "body_reflex", "leg_RF", "leg_LH"}) {
    Probe p(domain, std::string(name) + "_probe", nd::security_files(certs(), name));
    ASSERT_NE(p.p, nullptr) << name;
    EXPECT_EQ(p.writer<msg::RunControlPubSubType>(nd::kControlTopic, nd::Role::kControl), nullptr)
        << name << " made a writer of run/control";
  }
  const nd::SecurityFiles forged_files = forged_lf({"run/control"});
  count_refusals();
  g_refusals = 0;
  // The reader is there from the start, as a process of the run would be (one newcomer joining the running run
  // at a time: docs/security.md, Limits).
  Probe reader(domain, "leg_LF_reader", nd::security_files(certs(), "leg_LF"));
  auto* control_in = reader.reader<msg::RunControlPubSubType>(nd::kControlTopic, nd::Role::kControl);
  ASSERT_NE(control_in, nullptr);
  const std::string dir = fresh_dir("forged_stop");
  const Proc orch = start_run(dir, domain, {}, duration);
  wait_rows(orch, dir, 60);
  ASSERT_TRUE(running(orch)) << "the run ended before the intruder joined: " << slurp(orch.out);
  Probe forged(domain, "leg_LF_forged", forged_files);
  ASSERT_NE(forged.p, nullptr);
  auto* stop = forged.writer<msg::RunControlPubSubType>(nd::kControlTopic, nd::Role::kControl);
  ASSERT_NE(stop, nullptr);
  std::uint64_t run_id = 0;
  int matched = 0;
  long stops = 0;
  int refusals_during_run = 0;
  while (running(orch)) {
    refusals_during_run = g_refusals;
    msg::RunControl c;
    while (nd::take_one(control_in, c))
      if (c.command() == msg::CONTROL_START) run_id = c.run();
    matched = std::max(matched, nd::matched_readers(stop));
    if (run_id != 0) {
      msg::RunControl s;
      s.run(run_id);
      s.command(msg::CONTROL_STOP);
      stop->write(&s);
      ++stops;
    }
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(finish(orch), 0) << slurp(orch.out);
  EXPECT_NE(run_id, 0u) << "the LF identity never read the run's START: the STOP was never sent";
  EXPECT_GT(stops, 0);
  // The intruder existed only while the run went on: a refusal in the processes' logs (written out when they
  // leave) is theirs of it, during the run.
  EXPECT_GT(refusals_during_run, 0) << "no handshake with the system got as far as the permissions while the run went "
                                       "on: the test proves nothing";
  EXPECT_EQ(matched, 0);
  EXPECT_EQ(rows_without_loop_us(dir + "/telemetry.csv").size(), reference.size());
  expect_reference_unless_lapsed(dir, reference);
}

// Security changes nothing of a lockstep run: the secured run's telemetry equals the one with security off, value
// for value (apart from the wall-clock column), and both equal the in-process run. The secured run's processes
// said they were secured, the other's did not. Fast DDS 2.9.1 leaves some secured start-ups with a leg unmatched
// with the body reflex (the leg then goes on without it: docs/security.md); such a run is made again, at most
// three times, and one of the three must be whole.
TEST(Security, SecuredLockstepRunEqualsUnsecuredRun) {
  certs();
  const std::string off = fresh_dir("unsecured");
  std::string on, log;
  for (int attempt = 0; attempt < 3; ++attempt) {
    on = fresh_dir("secured_" + std::to_string(attempt));
    ASSERT_EQ(run(orchestrator_run("dds", on, test_domain(), {"duration=4", "hold_until=1", "security.enabled=true"}),
                  &log),
              0)
        << log;
    if (!liveliness_lapsed(on)) break;
    std::cout << "secured run " << attempt + 1 << ": a liveliness lapse or a leg without the reflex; made again\n";
  }
  ASSERT_FALSE(liveliness_lapsed(on)) << "three secured runs, none whole: " << slurp(on + "/summary.json");
  ASSERT_EQ(run(orchestrator_run("dds", off, test_domain(), {"duration=4", "hold_until=1", "security.enabled=false"}), &log), 0)
      << log;
  const auto a = rows_without_loop_us(on + "/telemetry.csv"), b = rows_without_loop_us(off + "/telemetry.csv");
  ASSERT_EQ(a.size(), 4u * 60u + 1u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, inprocess_reference());
  EXPECT_NE(a[60], a[200]) << "the robot did not move";
  for (const char* p : {"simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH"}) {
    EXPECT_NE(slurp(on + "/logs/" + p + ".log").find("DDS Security on"), std::string::npos) << p;
    EXPECT_EQ(slurp(off + "/logs/" + p + ".log").find("DDS Security on"), std::string::npos) << p;
  }
  EXPECT_NE(slurp(on + "/scenario.yaml").find("security:\n  enabled: true"), std::string::npos);
  EXPECT_NE(slurp(off + "/scenario.yaml").find("security:\n  enabled: false"), std::string::npos);
}

// An attached run whose faults restart a process is secured only when the orchestrator discovers by unicast
// alone ($NEUROLOCO_DISCOVERY loopback or peers:, as docker/compose.yaml gives every container): with Fast DDS's
// default discovery a restarted process stalled secured runs (docs/security.md, "Limits"), so the orchestrator
// then runs it unsecured and says so. No process is there to attach to: the run ends at its discovery timeout,
// after scenario.yaml has recorded the choice.
TEST(Security, AnAttachedRunThatRestartsAProcessIsSecuredOnlyWithUnicastDiscovery) {
  ::setenv(nd::kSecurityDirVariable, certs().c_str(), 1);
  for (const char* discovery : {"", "loopback", "peers:localhost"}) {
    const std::string dir = fresh_dir(std::string("attached_restarts_") + (*discovery ? discovery : "default"));
    ::setenv(nd::kDiscoveryVariable, discovery, 1);
    std::string out;
    run({kBin + "/orchestrator", "run", kSrc + "/scenarios/fault_leg.yaml", "--mode", "dds", "--attach",
         "--discovery-timeout", "1", "--domain", std::to_string(test_domain()), "--out", dir, "--no-figures"},
        &out);
    const bool secured = *discovery != '\0';
    EXPECT_EQ(out.find("restarts a process") == std::string::npos, secured) << discovery << ": " << out;
    EXPECT_EQ(out.find("the run is not secured") == std::string::npos, secured) << discovery << ": " << out;
    EXPECT_NE(slurp(dir + "/scenario.yaml").find(secured ? "security:\n  enabled: true" : "security:\n  enabled: false"),
              std::string::npos)
        << discovery << ": " << slurp(dir + "/scenario.yaml");
  }
  ::unsetenv(nd::kDiscoveryVariable);
  ::unsetenv(nd::kSecurityDirVariable);
}
