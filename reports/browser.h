#pragma once
// Headless Chromium (Debian's `chromium`), the renderer of report.pdf and of the tests that look
// at the pages: run with an argument vector (no shell), a fresh profile folder, no network
// services and a time limit, so that it never hangs and never reaches out.
#include <string>
#include <vector>

namespace ecpd::reports {

struct BrowserRun {
  int exit_code = -1;  // -1: killed at the time limit or could not start
  bool timed_out = false;
  std::string out, err;  // its stdout (e.g. --dump-dom) and stderr
};

// The chromium executable: $ECPD_CHROMIUM when set, else the first `chromium` or
// `chromium-browser` on PATH; "" when there is none.
std::string chromiumExecutable();

// `file://` URL of a local file (absolute; every byte outside the unreserved set and '/'
// percent-encoded).
std::string fileUrl(const std::string& path);

// Runs headless Chromium with its fixed options (--headless, --disable-gpu, no background
// networking, component updates, sync or first-run, a new --user-data-dir removed afterwards,
// --no-sandbox when running as root, where Chromium's sandbox cannot start) followed by
// `args`. Kills it and its children after `timeout_s`. Throws InputError when there is no
// chromium (naming the Debian package).
BrowserRun runChromium(const std::vector<std::string>& args, double timeout_s,
                       const std::string& purpose);

// Prints the HTML file to PDF (Chromium's print-to-PDF: the page's @page and print styles, no
// header or footer) and writes it to `pdf_path` atomically. Throws InputError naming the file
// when Chromium is missing, fails or runs out of time.
void printToPdf(const std::string& html_path, const std::string& pdf_path,
                double timeout_s = 180.0);

}  // namespace ecpd::reports
