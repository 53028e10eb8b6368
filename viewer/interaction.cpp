// The interactive window of a solution view: a trackball camera, the view's
// keys, and a left click without drag (or 'p') to pick.
#include <cstdlib>
#include <string>

#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

#include "viewer/solution_view.h"

namespace lcts::view {

namespace {

/// Trackball camera plus the view's keys; a click without drag picks.
class ViewerStyle : public vtkInteractorStyleTrackballCamera {
  public:
    static ViewerStyle* New();
    vtkTypeMacro(ViewerStyle, vtkInteractorStyleTrackballCamera)

        SolutionView* view = nullptr;

    void OnChar() override {
        vtkRenderWindowInteractor* rwi = this->Interactor;
        const char key = rwi->GetKeyCode();
        const std::string sym = rwi->GetKeySym() ? rwi->GetKeySym() : "";
        if (key == 'q' || key == 'Q') {
            rwi->ExitCallback();
            return;
        }
        if (key == 'p') {
            const int* pos = rwi->GetEventPosition();
            view->pick(pos[0], pos[1]);
        } else if (!view->handle_key(key, sym)) {
            return;  // other trackball keys (w, s, f, j, t, 3, u) are not used
        }
        rwi->Render();
    }
    void OnLeftButtonDown() override {
        const int* pos = this->Interactor->GetEventPosition();
        m_press[0] = pos[0];
        m_press[1] = pos[1];
        vtkInteractorStyleTrackballCamera::OnLeftButtonDown();
    }
    void OnLeftButtonUp() override {
        vtkInteractorStyleTrackballCamera::OnLeftButtonUp();
        const int* pos = this->Interactor->GetEventPosition();
        if (std::abs(pos[0] - m_press[0]) + std::abs(pos[1] - m_press[1]) <= 3) {
            view->pick(pos[0], pos[1]);
            this->Interactor->Render();
        }
    }

  private:
    int m_press[2] = {0, 0};
};
vtkStandardNewMacro(ViewerStyle);

}  // namespace

void run_interactive(SolutionView& view, vtkRenderWindow* window) {
    vtkNew<vtkRenderWindowInteractor> interactor;
    vtkNew<ViewerStyle> style;
    style->view = &view;
    interactor->SetInteractorStyle(style);
    interactor->SetRenderWindow(window);
    window->Render();
    interactor->Initialize();
    interactor->Start();
}

}  // namespace lcts::view
