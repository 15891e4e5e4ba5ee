#ifndef mpmcd_material_material_h
#define mpmcd_material_material_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The state of one material point that a constitutive law needs at a
   * trial state of the Newton iteration: the displacement gradient of the
   * step with respect to the positions at its start, and the point's state
   * at the start of the step.
   */
  template <int dim>
  struct MaterialState
  {
    /** grad(u) over the step, u the nodal displacement. */
    Tensor<2, dim> displacement_gradient;
    /** Deformation gradient at the start of the step. */
    Tensor<2, dim> old_deformation_gradient;
    /** Cauchy stress at the start of the step. */
    SymmetricTensor<2, dim> old_stress;
  };



  /**
   * The interface of a constitutive law. A new material is one class
   * derived from this one plus one line that registers it with
   * MaterialFactory; it declares and parses its own subsection of the body's
   * parameters.
   */
  template <int dim>
  class Material
  {
  public:
    /**
     * Destructor.
     */
    virtual ~Material() = default;

    /**
     * Read the material's parameters; @p prm is inside the material's
     * subsection.
     */
    virtual void
    parse_parameters(ParameterHandler &prm) = 0;

    /**
     * Cauchy stress at the trial state.
     */
    virtual SymmetricTensor<2, dim>
    stress(const MaterialState<dim> &state) const = 0;

    /**
     * The stress that the residual integrates over the point's volume at the
     * start of the step, at the trial state: the first Piola-Kirchhoff
     * stress of the step, P = J_s sigma F_s^{-T} with F_s = I + grad(u), for
     * a finite-strain law; the Cauchy stress itself for a small-strain law.
     * The internal force of node i is -V_p P grad N_i(x_p).
     */
    virtual Tensor<2, dim>
    step_stress(const MaterialState<dim> &state) const = 0;

    /**
     * The consistent tangent dP_ij / d(grad u)_kl of step_stress() at the
     * trial state (material and geometric parts).
     */
    virtual Tensor<4, dim>
    step_tangent(const MaterialState<dim> &state) const = 0;

    /**
     * Whether the tangent stays the same over a step, so that one
     * factorisation serves all Newton iterations.
     */
    virtual bool
    tangent_is_constant() const = 0;

    /**
     * Strain energy per unit current volume of a point with stress
     * @p stress and deformation gradient @p F.
     */
    virtual double
    strain_energy_density(const SymmetricTensor<2, dim> &stress,
                          const Tensor<2, dim>          &F) const = 0;

    /**
     * Von Mises stress of a point with Cauchy stress @p stress and
     * deformation gradient @p F, with the out-of-plane stress of the 2D
     * model.
     */
    virtual double
    von_mises_stress(const SymmetricTensor<2, dim> &stress,
                     const Tensor<2, dim>          &F) const = 0;

    /**
     * The P-wave modulus (lambda + 2 mu of the model) in the undeformed
     * state: with the density it gives the elastic wave speed.
     */
    virtual double
    p_wave_modulus() const = 0;
  };



  /**
   * The registry of constitutive laws. Each law registers its name, the
   * description that documents it, a function that declares its parameters
   * and one that creates it.
   */
  template <int dim>
  class MaterialFactory
  {
  public:
    /**
     * Declares a law's parameters into the current subsection.
     */
    using Declarer = std::function<void(ParameterHandler &)>;

    /**
     * Creates an (unparsed) instance of a law.
     */
    using Creator = std::function<std::unique_ptr<Material<dim>>()>;

    /**
     * Register a law. Called from a static object in the law's .cc file.
     */
    static void
    register_material(const std::string &name,
                      const std::string &description,
                      const Declarer    &declare,
                      const Creator     &create);

    /**
     * The names of all laws, separated by '|', for a Patterns::Selection.
     */
    static std::string
    names();

    /**
     * The descriptions of all laws, for the documentation of the
     * selection parameter.
     */
    static std::string
    descriptions();

    /**
     * Declare the subsection of every law (named after the law, first
     * letter upper case) in the current subsection of @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Create the law @p name and parse its subsection from @p prm.
     */
    static std::unique_ptr<Material<dim>>
    create(const std::string &name, ParameterHandler &prm);

    /**
     * The subsection name of a law.
     */
    static std::string
    subsection_name(const std::string &name);

  private:
    struct Entry
    {
      std::string description;
      Declarer    declare;
      Creator     create;
    };

    static std::map<std::string, Entry> &
    registry();
  };
} // namespace mpmcd

/**
 * Register the material class @p classname under @p name with the
 * documentation @p description, for dim = 2 and 3.
 */
#define MPMCD_REGISTER_MATERIAL(classname, name, description)            \
  namespace                                                              \
  {                                                                      \
    template <int dim>                                                   \
    struct Register##classname                                           \
    {                                                                    \
      Register##classname()                                              \
      {                                                                  \
        ::mpmcd::MaterialFactory<dim>::register_material(                \
          name,                                                          \
          description,                                                   \
          &::mpmcd::classname<dim>::declare_parameters,                  \
          []() { return std::make_unique<::mpmcd::classname<dim>>(); }); \
      }                                                                  \
    };                                                                   \
    const Register##classname<2> register_##classname##_2d;              \
    const Register##classname<3> register_##classname##_3d;              \
  }

#endif
