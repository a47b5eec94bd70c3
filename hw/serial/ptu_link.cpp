#include "hw/serial/ptu_link.hpp"

#include <poll.h>
#include <unistd.h>
#include <sys/eventfd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <system_error>

namespace fovea::hw::ptu {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// A reply as the unit sent it, for events.
std::string as_sent(const ReplyItem& r) {
  if (r.kind == ReplyItem::Kind::error) return printable("! " + r.text);
  return printable(r.text.empty() ? "*" : "* " + r.text);
}

}  // namespace

PtuLink::PtuLink(const std::string& device, int baud, double reply_timeout, EventSink sink)
    : port_(device, baud), reply_timeout_(reply_timeout), sink_(std::move(sink)) {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::system_error(errno, std::generic_category(), device + ": eventfd");
}

PtuLink::~PtuLink() { ::close(wake_fd_); }

void PtuLink::wake() {
  uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
}

void PtuLink::quit() {
  quit_ = true;
  wake();
}

void PtuLink::clear_wake() {
  uint64_t n = 0;
  (void)!::read(wake_fd_, &n, sizeof n);
}

void PtuLink::report(const ReplyItem& item) {
  if (item.kind == ReplyItem::Kind::limit) {
    sink_("ptu.limit", {{"axis", item.axis == 'P' ? "pan" : "tilt"}, {"device", path()}});
  } else if (item.kind == ReplyItem::Kind::garbage && !outage_) {
    // While out of contact, fragments of late replies are expected: resync() drops them.
    sink_("ptu.garbage", {{"bytes", printable(item.text)}, {"length", item.text.size()}, {"device", path()}});
  }
}

void PtuLink::lose_contact(const char* event, json payload) {
  if (!outage_) {
    payload["device"] = path();
    sink_(event, std::move(payload));
  }
  outage_ = true;
}

void PtuLink::read_into_items() { parser_.feed(port_.read_available(), items_); }

void PtuLink::handle_unsolicited() {
  for (const ReplyItem& item : items_) {
    if (item.kind == ReplyItem::Kind::ok || item.kind == ReplyItem::Kind::error) {
      if (!outage_ && item.text != firmware_)
        sink_("ptu.garbage", {{"bytes", as_sent(item)}, {"reason", "a reply to no command"}, {"device", path()}});
    } else {
      report(item);
    }
  }
  items_.clear();
}

bool PtuLink::satisfies(const ReplyItem& reply, Expect expect, Answer& answer) {
  if (expect == Expect::firmware) {
    // Resynchronising: every reply before the firmware string is a late one.
    if (reply.kind != ReplyItem::Kind::ok || reply.text != firmware_) return false;
    answer = {Answer::Status::ok, reply.text, 0};
    return true;
  }
  if (reply.kind == ReplyItem::Kind::error) {
    answer = {Answer::Status::refused, reply.text, 0};
    return true;
  }
  // A late `V` answer from an earlier resync attempt: never the reply to this command.
  if (!firmware_.empty() && reply.text == firmware_) return false;
  std::optional<double> v;
  switch (expect) {
    case Expect::ack:
      if (!reply.text.empty()) return false;
      break;
    case Expect::number:
      if (!(v = first_number(reply.text))) return false;
      break;
    case Expect::text:
      if (std::none_of(reply.text.begin(), reply.text.end(),
                       [](char c) { return std::isalpha(static_cast<unsigned char>(c)); }))
        return false;
      break;
    case Expect::firmware: break;
  }
  answer = {Answer::Status::ok, reply.text, v.value_or(0)};
  return true;
}

PtuLink::Answer PtuLink::ask(std::string_view op, std::optional<long> arg, Expect expect, bool quiet) {
  Answer answer;
  if (quit_) return {Answer::Status::quit, {}, 0};
  std::string cmd = arg ? format_command(op, *arg) : format_command(op);
  std::string shown = cmd.substr(0, cmd.size() - 1);
  try {
    read_into_items();
    handle_unsolicited();
    parser_.expect_echo(cmd);
    port_.write_all(cmd, reply_timeout_);
    double deadline = now_s() + reply_timeout_;
    for (;;) {
      for (size_t i = 0; i < items_.size(); ++i) {
        const ReplyItem& item = items_[i];
        if (item.kind == ReplyItem::Kind::limit || item.kind == ReplyItem::Kind::garbage) {
          report(item);
        } else if (satisfies(item, expect, answer)) {
          items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
          if (answer.status == Answer::Status::refused && !quiet)
            sink_("ptu.error", {{"command", shown}, {"message", answer.text}, {"device", path()}});
          return answer;
        } else if (expect != Expect::firmware && !outage_ && item.text != firmware_) {
          // A reply of the wrong kind: a late one, or one this command should not get.
          sink_("ptu.garbage",
                {{"bytes", as_sent(item)}, {"reason", "a reply that does not fit " + shown}, {"device", path()}});
        }
      }
      items_.clear();
      double left = deadline - now_s();
      if (left <= 0) {
        parser_.flush(items_);
        for (const ReplyItem& item : items_) report(item);
        items_.clear();
        lose_contact("ptu.timeout", {{"command", shown}, {"timeout", reply_timeout_}});
        return {Answer::Status::no_reply, {}, 0};
      }
      serial::SerialPort::Wait w = port_.wait(left, wake_fd_);
      if (w == serial::SerialPort::Wait::woken) {
        clear_wake();  // a new request: it waits for this reply; only quit() cuts the wait short
        if (quit_) return {Answer::Status::quit, {}, 0};
      } else if (w == serial::SerialPort::Wait::readable) {
        read_into_items();
      }
    }
  } catch (const std::system_error& e) {
    lose_contact("ptu.error", {{"command", shown}, {"message", e.what()}});
    return {Answer::Status::no_reply, {}, 0};
  }
}

bool PtuLink::resync() {
  try {
    port_.discard_input();
  } catch (const std::system_error&) {
    // ask() reports it (once per outage) if the line is really gone.
  }
  parser_.reset();
  items_.clear();
  if (!ask("V", {}, Expect::firmware).ok()) return false;
  outage_ = false;
  return true;
}

void PtuLink::idle(double timeout_s) {
  if (outage_) {
    // The port may be hung up (readable at once, for ever): wait on wake() alone.
    pollfd pfd{wake_fd_, POLLIN, 0};
    if (::poll(&pfd, 1, static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000))) > 0) clear_wake();
    return;
  }
  try {
    serial::SerialPort::Wait w = port_.wait(timeout_s, wake_fd_);
    if (w == serial::SerialPort::Wait::woken) {
      clear_wake();
    } else if (w == serial::SerialPort::Wait::readable) {
      read_into_items();
      handle_unsolicited();
    }
  } catch (const std::system_error& e) {
    lose_contact("ptu.error", {{"message", e.what()}});
  }
}

}  // namespace fovea::hw::ptu
