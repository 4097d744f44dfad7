#include "master_watch.h"

#include <pthread.h>

#include <ros/connection_manager.h>
#include <ros/console.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/service_manager.h>
#include <ros/this_node.h>
#include <ros/xmlrpc_manager.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace yamabico_leg {
namespace {

// Calls the master once (never waits for an absent one); false when it cannot be reached or
// answers with an error.
bool callMaster(const std::string& method, XmlRpc::XmlRpcValue& request,
                XmlRpc::XmlRpcValue* payload) {
  XmlRpc::XmlRpcValue response;
  return ros::master::execute(method, request, response, *payload, /*wait_for_master=*/false);
}

// Calls this node's own XML-RPC server (roscpp's slave API); the payload of its answer.
bool callSelf(const std::string& method, const XmlRpc::XmlRpcValue& request,
              XmlRpc::XmlRpcValue* payload) {
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(ros::XMLRPCManager::instance()->getServerURI(), host, port))
    return false;
  XmlRpc::XmlRpcClient* client = ros::XMLRPCManager::instance()->getXMLRPCClient(host, port, "/");
  XmlRpc::XmlRpcValue response;
  const bool ok =
      client->execute(method.c_str(), request, response) &&
      ros::XMLRPCManager::instance()->validateXmlrpcResponse(method, response, *payload);
  ros::XMLRPCManager::instance()->releaseXMLRPCClient(client);
  if (!ok) *payload = XmlRpc::XmlRpcValue();
  return ok;
}

XmlRpc::XmlRpcValue callerRequest() {
  XmlRpc::XmlRpcValue request;
  request[0] = ros::this_node::getName();
  return request;
}

}  // namespace

MasterWatch::MasterWatch(ros::WallDuration period) : period_(period) {}

MasterWatch::~MasterWatch() { stop(); }

void MasterWatch::start() {
  stopping_ = false;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "master_watch");  // top -H (doc/architecture.md)
    run();
  });
}

std::shared_ptr<MasterWatch> MasterWatch::shared(ros::WallDuration period) {
  static std::mutex mutex;
  static std::weak_ptr<MasterWatch> current;
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<MasterWatch> watch = current.lock();
  if (!watch) {
    if (period.isZero()) return nullptr;
    watch = std::make_shared<MasterWatch>(period);
    watch->start();
    current = watch;
  }
  return watch;
}

void MasterWatch::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

int MasterWatch::masterPid() {
  XmlRpc::XmlRpcValue request = callerRequest();
  XmlRpc::XmlRpcValue payload;
  if (!callMaster("getPid", request, &payload) || payload.getType() != XmlRpc::XmlRpcValue::TypeInt)
    return -1;
  return static_cast<int>(payload);
}

std::vector<std::string> MasterWatch::servicesAtMaster() const {
  XmlRpc::XmlRpcValue request = callerRequest();
  XmlRpc::XmlRpcValue state;
  std::vector<std::string> services;
  if (!callMaster("getSystemState", request, &state) ||
      state.getType() != XmlRpc::XmlRpcValue::TypeArray || state.size() < 3)
    return services;
  XmlRpc::XmlRpcValue& listed = state[2];  // [[service, [provider...]]...]
  const std::string self = ros::this_node::getName();
  for (int i = 0; i < listed.size(); ++i) {
    XmlRpc::XmlRpcValue& providers = listed[i][1];
    for (int j = 0; j < providers.size(); ++j) {
      if (static_cast<std::string>(providers[j]) == self) {
        services.push_back(static_cast<std::string>(listed[i][0]));
        break;
      }
    }
  }
  return services;
}

std::pair<int, int> MasterWatch::registerAgain(const std::vector<std::string>& services) const {
  const std::string self = ros::this_node::getName();
  const std::string caller_api = ros::XMLRPCManager::instance()->getServerURI();
  int topics = 0;
  int registered_services = 0;

  // roscpp keeps its lists of topics (with their types) private; its slave API, this node's own
  // XML-RPC server, serves them.
  XmlRpc::XmlRpcValue publications;   // [[topic, type]...]
  XmlRpc::XmlRpcValue subscriptions;  // [[topic, type]...]
  callSelf("getPublications", callerRequest(), &publications);
  callSelf("getSubscriptions", callerRequest(), &subscriptions);
  for (int i = 0; i < publications.size(); ++i) {
    XmlRpc::XmlRpcValue request;
    request[0] = self;
    request[1] = publications[i][0];
    request[2] = publications[i][1];
    request[3] = caller_api;
    XmlRpc::XmlRpcValue payload;
    if (callMaster("registerPublisher", request, &payload)) ++topics;
  }
  for (int i = 0; i < subscriptions.size(); ++i) {
    XmlRpc::XmlRpcValue request;
    request[0] = self;
    request[1] = subscriptions[i][0];
    request[2] = subscriptions[i][1];
    request[3] = caller_api;
    XmlRpc::XmlRpcValue publishers;  // the URIs of the topic's publishers
    if (!callMaster("registerSubscriber", request, &publishers)) continue;
    ++topics;
    // As roscpp does when it subscribes: connect to the publishers the master knows.
    XmlRpc::XmlRpcValue update;
    update[0] = self;
    update[1] = subscriptions[i][0];
    update[2] = publishers;
    XmlRpc::XmlRpcValue ignored;
    callSelf("publisherUpdate", update, &ignored);
  }

  const std::string service_api = "rosrpc://" + ros::network::getHost() + ":" +
                                  std::to_string(ros::ConnectionManager::instance()->getTCPPort());
  for (const std::string& service : services) {
    if (!ros::ServiceManager::instance()->lookupServicePublication(service)) continue;  // gone
    XmlRpc::XmlRpcValue request;
    request[0] = self;
    request[1] = service;
    request[2] = service_api;
    request[3] = caller_api;
    XmlRpc::XmlRpcValue payload;
    if (callMaster("registerService", request, &payload)) ++registered_services;
  }
  return {topics, registered_services};
}

void MasterWatch::run() {
  int known_pid = masterPid();
  std::vector<std::string> services =
      known_pid > 0 ? servicesAtMaster() : std::vector<std::string>();
  bool reachable = known_pid > 0;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::nanoseconds(period_.toNSec()),
                         [this] { return stopping_; })) {
    lock.unlock();
    const int pid = masterPid();
    if (pid < 0) {
      if (reachable)
        ROS_WARN("ROS master (pid %d) unreachable; re-registering when it is back", known_pid);
      reachable = false;
    } else if (!reachable || pid != known_pid) {
      const auto [topics, registered] = registerAgain(services);
      ROS_INFO("ROS master restarted (pid %d -> %d): re-registered %d topics and %d services",
               known_pid, pid, topics, registered);
      known_pid = pid;
      reachable = true;
    } else {
      // The master we registered with: keep its list of our services for the next restart.
      std::vector<std::string> listed = servicesAtMaster();
      if (!listed.empty()) services = std::move(listed);
    }
    lock.lock();
  }
}

}  // namespace yamabico_leg
