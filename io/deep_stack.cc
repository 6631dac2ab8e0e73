// RunOnDeepStack: see deep_stack.h.
#include <blockwork/io/deep_stack.h>

#include <pthread.h>

#include <exception>

namespace blockwork::io::internal {

namespace {

struct Job {
  const std::function<void()>* work;
  std::exception_ptr error;
};

void* Run(void* arg) {
  Job* job = static_cast<Job*>(arg);
  try {
    (*job->work)();
  } catch (...) {
    job->error = std::current_exception();
  }
  return nullptr;
}

}  // namespace

void RunOnDeepStack(const std::function<void()>& work) {
  Job job{&work, nullptr};
  pthread_attr_t attr;
  bool started = false;
  pthread_t thread;
  if (pthread_attr_init(&attr) == 0) {
    if (pthread_attr_setstacksize(&attr, static_cast<size_t>(kDeepStackBytes)) == 0) {
      started = pthread_create(&thread, &attr, &Run, &job) == 0;
    }
    pthread_attr_destroy(&attr);
  }
  if (!started) {
    work();
    return;
  }
  pthread_join(thread, nullptr);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace blockwork::io::internal
