// Who may command (docs/protocol.md, Access): the token, the original dialect, listening off loopback.
#include <sys/stat.h>

#include <chrono>
#include <filesystem>

#include "kme/testing/process.hpp"
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

namespace fs = std::filesystem;

bool starts(const std::string& line, const std::string& prefix) { return line.rfind(prefix, 0) == 0; }

// a private directory with a token file
struct TokenDir {
  fs::path path;
  TokenDir() {
    char name[] = "/tmp/kme-access-XXXXXX";
    path = mkdtemp(name);
  }
  ~TokenDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& token, fs::perms perms = fs::perms::owner_read | fs::perms::owner_write) {
    auto p = path / "token";
    spit(p, token + "\n");
    fs::permissions(p, perms);
    return p.string();
  }
};

const std::string token = "s3cret-token-4242";

TEST(ServerNetAccess, WithATokenOnlyItsHoldersCommand) {
  TokenDir dir;
  ServerProcess server({"--backend", "ideal", "--token", dir.file(token)});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext stranger(server.port(), "stranger");
  TestClient wrong_c(server.port());
  const auto wrong_hello = wrong_c.request("hello%1%wrong%token=not-the-token");
  ASSERT_TRUE(starts(wrong_hello, "hello%")) << wrong_hello;
  TestClient holder(server.port());
  ASSERT_TRUE(starts(holder.request("hello%1%holder%token=" + token), "hello%"));

  const auto target = values_line("goto", pose_at(0.6), "0.5");
  for (TestClient* c : {static_cast<TestClient*>(&stranger), &wrong_c}) {
    auto r = c->request(target);
    EXPECT_TRUE(starts(r, "error 403 ")) << r;
    EXPECT_NE(r.find("token"), std::string::npos) << r;
    EXPECT_TRUE(starts(c->request("take_control"), "error 403 "));
    EXPECT_TRUE(starts(c->request("stiffness%all%0"), "error 403 "));
    // a button press would store poses in the holder's editor: the token's too
    EXPECT_TRUE(starts(c->request("button%chest"), "error 403 ")) << "button without the token";
    // observing still works
    EXPECT_TRUE(starts(c->request("get_pose"), "pose%"));
  }
  EXPECT_TRUE(starts(holder.request(target), "ok%goto%"));
  EXPECT_EQ(holder.request("control"), "control%you");
  EXPECT_EQ(holder.request("button%chest"), "ok%button");
}

TEST(ServerNetAccess, WithATokenItsHolderAlwaysGetsInHoweverBusyTheStrangers) {
  // strangers filling every place and talking all the time (they locked every newcomer out): a
  // newcomer takes the place of the quietest stranger; a holder, once it said hello, keeps its own
  TokenDir dir;
  ServerProcess server({"--backend", "ideal", "--token", dir.file(token), "--max-sessions", "4"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  std::vector<std::unique_ptr<TestClient>> strangers;
  for (int i = 0; i < 4; ++i) {
    strangers.push_back(std::make_unique<TestClient>(server.port()));
    ASSERT_TRUE(starts(strangers.back()->request("hello%1%stranger"), "hello%"));
  }
  for (auto& s : strangers) ASSERT_EQ(s->request("ping%busy"), "pong%busy");
  const auto t0 = std::chrono::steady_clock::now();
  TestClient holder(server.port());
  const auto hello = holder.request("hello%1%holder%token=" + token);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(starts(hello, "hello%")) << hello;
  EXPECT_LT(waited, 1.0);
  EXPECT_EQ(holder.request("take_control"), "ok%take_control");
  // the quietest stranger (the first to have spoken last) was told why and closed
  auto told = strangers[0]->reply(3000);
  ASSERT_TRUE(told);
  EXPECT_TRUE(starts(*told, "error 408 closed to make room for a new connection: the server is full, and this session has no token"))
      << *told;
  // more strangers come: they take strangers' places, never the holder's
  for (int i = 0; i < 6; ++i) {
    TestClient late(server.port());
    late.request("hello%1%late");
  }
  EXPECT_EQ(holder.request("control"), "control%you");
}

TEST(ServerNetAccess, WithATokenStrangersHaveTheirOwnSmallerCap) {
  // room for 8, strangers for 3: a fourth stranger closes the quietest one, holders are not counted
  TokenDir dir;
  ServerProcess server({"--backend", "ideal", "--token", dir.file(token), "--max-sessions", "8", "--max-strangers", "3"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient holder(server.port());
  ASSERT_TRUE(starts(holder.request("hello%1%holder%token=" + token), "hello%"));
  std::vector<std::unique_ptr<TestClient>> strangers;
  for (int i = 0; i < 3; ++i) {
    strangers.push_back(std::make_unique<TestClient>(server.port()));
    ASSERT_TRUE(starts(strangers.back()->request("hello%1%stranger"), "hello%"));
  }
  for (auto& s : strangers) ASSERT_EQ(s->request("ping%busy"), "pong%busy");
  TestClient fourth(server.port());
  ASSERT_TRUE(starts(fourth.request("hello%1%fourth"), "hello%"));
  auto told = strangers[0]->reply(3000);
  ASSERT_TRUE(told) << "the quietest stranger was not closed";
  EXPECT_TRUE(starts(*told, "error 408 closed to make room")) << *told;
  for (std::size_t i = 1; i < strangers.size(); ++i) EXPECT_EQ(strangers[i]->request("ping%x"), "pong%x");
  EXPECT_EQ(holder.request("ping%h"), "pong%h");
  // a second holder still gets in (a stranger makes room), and keeps its place
  TestClient second(server.port());
  ASSERT_TRUE(starts(second.request("hello%1%second%token=" + token), "hello%"));
  EXPECT_EQ(second.request("ping%s"), "pong%s");
}

TEST(ServerNetAccess, WithATokenASessionThatDoesNotSayHelloInTimeIsClosed) {
  TokenDir dir;
  ServerProcess server({"--backend", "ideal", "--token", dir.file(token), "--hello-timeout", "0.5"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient silent(server.port());
  TestClient observer(server.port());
  ASSERT_TRUE(starts(observer.request("hello%1%observer"), "hello%"));
  const auto t0 = std::chrono::steady_clock::now();
  // (a silent session counts as the original dialect and is sent its idle poses meanwhile)
  auto told = silent.reply(5000);
  while (told && starts(*told, "pose%")) told = silent.reply(5000);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(told) << "a session that said nothing was not closed";
  EXPECT_TRUE(starts(*told, "error 408 no hello within 0.5 s")) << *told;
  EXPECT_LT(waited, 3.0);
  // one that said hello (without the token: an observer) stays
  EXPECT_EQ(observer.request("ping%still"), "pong%still");
}

TEST(ServerNetAccess, WithATokenTheOriginalDialectOnlyObservesUnlessAllowed) {
  TokenDir dir;
  const auto file = dir.file(token);
  {
    ServerProcess server({"--backend", "ideal", "--token", file});
    ASSERT_TRUE(server.ok()) << server.first_line();
    Ext holder(server.port(), "holder");
    ASSERT_EQ(holder.request("hello%1%holder%token=" + token).rfind("hello%", 0), 0u);
    ASSERT_EQ(holder.request("stiffness%all%1"), "ok%stiffness");
    const auto before = holder.target();
    // the line that made the robot limp and took control from an extended client
    TestClient original(server.port());
    original.send_line("stiffness_off_all");
    original.send_line(values_line("play", pose_at(0.8), "1.00"));
    std::optional<std::string> line;
    do line = original.read_line(3000);
    while (line && starts(*line, "pose%"));
    ASSERT_TRUE(line);
    EXPECT_TRUE(starts(*line, "error 403 ")) << *line;
    EXPECT_NE(line->find("--allow-original"), std::string::npos) << *line;
    sleep_ms(700);
    EXPECT_EQ(holder.request("control"), "control%you");
    EXPECT_EQ(values_of(holder.request("get_stiffness")), std::vector<double>(22, 1.0));
    EXPECT_LT(max_diff(holder.target(), before), 1e-9);
  }
  {
    ServerProcess server({"--backend", "ideal", "--token", file, "--allow-original"});
    ASSERT_TRUE(server.ok()) << server.first_line();
    Ext observer(server.port());
    TestClient original(server.port());
    original.send_line(values_line("play", pose_at(0.8), "0.50"));
    EXPECT_TRUE(eventually([&] { return max_diff(observer.target(), pose_at(0.8)) < 1e-3; }, 5000));
  }
}

TEST(ServerNetAccess, NoTokenNoNetworkUnlessInsecure) {
  TokenDir dir;
  const auto run = [&](std::vector<std::string> args, const std::string& tag) {
    std::string error;
    std::vector<std::string> all = {"--backend", "ideal", "--listen", "0.0.0.0", "--port", std::to_string(free_port())};
    all.insert(all.end(), args.begin(), args.end());
    pid_t pid = spawn_program(KME_SERVER_BINARY, all, dir.path, tag, &error);
    EXPECT_GT(pid, 0) << error;
    return pid;
  };
  auto refused = finish_program(run({}, "refused"), dir.path, "refused", std::chrono::seconds(20));
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("refusing to listen on 0.0.0.0 without a token"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--insecure"), std::string::npos) << refused.err;
  // with --insecure, or with a token, it listens (and stops on SIGTERM)
  for (const auto& args : {std::vector<std::string>{"--insecure"}, std::vector<std::string>{"--token", dir.file(token)}}) {
    pid_t pid = run(args, "listening");
    ASSERT_TRUE(eventually([&] { return slurp(dir.path / "listening.out").find("listening on 0.0.0.0:") != std::string::npos; },
                           15000))
        << slurp(dir.path / "listening.err");
    kill(pid, SIGTERM);
    EXPECT_EQ(finish_program(pid, dir.path, "listening", std::chrono::seconds(20)).code, 0);
  }
}

TEST(ServerNetAccess, ABadOrExposedTokenFileIsSaidSo) {
  TokenDir dir;
  auto shortrun = finish_program(
      [&] {
        std::string e;
        return spawn_program(KME_SERVER_BINARY, {"--backend", "ideal", "--token", dir.file("short")}, dir.path, "short", &e);
      }(),
      dir.path, "short", std::chrono::seconds(20));
  EXPECT_EQ(shortrun.code, 2);
  EXPECT_NE(shortrun.err.find("8 to 256 characters"), std::string::npos) << shortrun.err;
  ServerProcess exposed({"--backend", "ideal", "--token", dir.file(token, fs::perms::owner_read | fs::perms::others_read)});
  ASSERT_TRUE(exposed.ok());
  // the warning goes to stderr, which ServerProcess leaves to the test's; the server runs
  Ext c(exposed.port());
  EXPECT_EQ(c.request("ping%1"), "pong%1");
}

}  // namespace
