#ifndef mpmcd_contact_contact_solver_h
#define mpmcd_contact_contact_solver_h

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <map>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The compliance G of the contact problem, stored by 2x2 blocks of pairs
   * of contacts: two contacts couple only where they act on the same body,
   * so that the storage and a Gauss-Seidel sweep cost what the couplings
   * do, not the square of the number of contacts.
   */
  class ContactCompliance
  {
  public:
    /**
     * One column of blocks: for each coupled contact c2, in increasing
     * order, the block G(2 c2 + r2, 2 c + r) stored at [2 r2 + r].
     */
    using Column = std::vector<std::pair<unsigned int, std::array<double, 4>>>;

    /**
     * Make an empty (zero) m x n compliance; m = n = 2 n_contacts.
     */
    void
    reinit(const unsigned int m, const unsigned int n);

    /**
     * Number of rows.
     */
    unsigned int
    m() const;

    /**
     * Number of columns.
     */
    unsigned int
    n() const;

    /**
     * Entry (i, j); zero where no block is stored.
     */
    double
    operator()(const unsigned int i, const unsigned int j) const;

    /**
     * Writable entry (i, j); creates its block.
     */
    double &
    operator()(const unsigned int i, const unsigned int j);

    /**
     * A direction (c, r) of a contact: c the contact, r = 0 its normal, 1
     * its tangent.
     */
    using Direction = std::pair<unsigned int, unsigned int>;

    /**
     * Add @p factor times the dense blocks of the bodies, one after another
     * in @p values: for body b, entry (i, j) of its rows[b].size() x
     * columns[b].size() row-major block belongs to row 2 c_i + r_i, (c_i,
     * r_i) = @p rows[b][i], and column 2 c_j + r_j, (c_j, r_j) =
     * @p columns[b][j]; both sorted by (c, r). Only the columns named get
     * blocks. The columns are filled on threads, each from the bodies in
     * their order: the same sums as one body after another.
     */
    void
    add(const std::vector<std::vector<Direction>> &rows,
        const std::vector<std::vector<Direction>> &columns,
        const double                              *values,
        const double                               factor);

    /**
     * One term of an entry of G, for add_terms(): G(2 row + r, 2 column +
     * s) += value, with entry = 2 r + s.
     */
    struct Term
    {
      /** The contact of the column. */
      unsigned int column;
      /** The contact of the row. */
      unsigned int row;
      /** 2 r + s, the entry within the block. */
      unsigned int entry;
      /** The value added. */
      double value;
    };

    /**
     * Add every term of @p terms (which it sorts): the same sums as
     * operator()(i, j) += value term after term, the terms of one entry in
     * the order of the list, at the cost of one sort instead of a search
     * and an insertion per term.
     */
    void
    add_terms(std::vector<Term> &terms);

    /**
     * The block G(2 c2 + ., 2 c + .) of column @p c, or nullptr where none
     * is stored.
     */
    const std::array<double, 4> *
    block(const unsigned int c2, const unsigned int c) const;

    /**
     * v += G f.
     */
    void
    vmult_add(Vector<double> &v, const Vector<double> &f) const;

    /**
     * The normal rows of v += G f: v(2 c) for every contact c, the same
     * bits as vmult_add() there; the tangential rows of @p v are left as
     * they are, and the columns of contacts without force are skipped.
     */
    void
    vmult_add_normal(Vector<double> &v, const Vector<double> &f) const;

    /**
     * Set from a dense matrix (for tests), storing the nonzero blocks.
     */
    void
    copy_from(const FullMatrix<double> &G);

    /**
     * The blocks of the column of contact @p c.
     */
    const Column &
    column(const unsigned int c) const;

    /**
     * Number of stored blocks.
     */
    std::size_t
    n_blocks() const;

  private:
    unsigned int        n_rows = 0;
    std::vector<Column> columns;

    /**
     * Add one column of a body's block, direction @p r of the contact whose
     * column is @p column: its entry for row i is values[i n] (@p values
     * points at the column's first entry of the row-major block with @p n
     * columns), row i being @p row_directions[i], whose contacts in order
     * are @p row_contacts. First a zero block for each row contact the
     * column does not have yet, unless @p have_rows, then the values;
     * @p merged is scratch.
     */
    static void
    add_to_column(Column                          &column,
                  const std::vector<unsigned int> &row_contacts,
                  const std::vector<Direction>    &row_directions,
                  const unsigned int               r,
                  const double                    *values,
                  const unsigned int               n,
                  const bool                       have_rows,
                  const double                     factor,
                  Column                          &merged);
  };



  /**
   * The local relation of the contact problem of one Newton iteration, in
   * the contact frames (normal, tangent) of the n_contacts() contacts:
   * relative end-of-step velocities v = v_free + G f, where the unknowns f
   * are the contact forces (entry 2c the normal, 2c+1 the tangential force
   * of contact c).
   */
  struct ContactProblem
  {
    /**
     * Number of contacts.
     */
    unsigned int
    n_contacts() const
    {
      return lower_bound.size();
    }

    /**
     * The compliance G, 2 n_contacts x 2 n_contacts: symmetric; the
     * tangential rows and columns of frictionless contacts are left zero
     * (never used).
     */
    ContactCompliance compliance;
    /** Free relative velocities, 2 n_contacts. */
    Vector<double> free_velocity;
    /**
     * Signorini bound b_c: a contact pushes only while v_n would fall below
     * it; f_n >= 0, v_n >= b_c, f_n (v_n - b_c) = 0.
     */
    std::vector<double> lower_bound;
    /** Coulomb friction coefficient per contact: |f_t| <= mu f_n. */
    std::vector<double> friction;
  };



  /**
   * What the contact solve did.
   */
  struct ContactSolverResult
  {
    /** Gauss-Seidel sweeps performed. */
    unsigned int sweeps = 0;
    /** Whether the max-norm test was met. */
    bool converged = false;
    /** Largest relative change of a force in the last sweep. */
    double change = 0;
  };



  /**
   * Status of a contact in a solution.
   */
  enum class ContactStatus
  {
    /** No force. */
    open,
    /** Normal force, no slip. */
    sticking,
    /** Normal force, friction on the Coulomb cone. */
    sliding
  };



  /**
   * Solve one contact's Signorini-Coulomb problem exactly for the 2x2 block
   * @p g (g[0] = G_nn, g[1] = G_nt, g[2] = G_tt) given the velocity
   * @p w_n, @p w_t that the other contacts and the free motion produce.
   * Returns the force (f_n, f_t) in @p f.
   */
  void
  solve_local_contact(const double g[3],
                      const double w_n,
                      const double w_t,
                      const double lower_bound,
                      const double friction,
                      double       f[2]);

  /**
   * Projected block Gauss-Seidel for @p problem, starting from the forces in
   * @p forces (a warm start) and stopping when the largest change of a force
   * in a sweep, relative to the largest force, is below @p tolerance (a max
   * norm), or after @p max_sweeps sweeps. If @p normal_velocity is given,
   * it returns the normal end velocities of the forces found, entry c the
   * normal row 2 c of v_free + G f (summed afresh, as
   * ContactCompliance::vmult_add_normal() does, not the sweeps' running
   * sums).
   */
  ContactSolverResult
  solve_contacts(const ContactProblem &problem,
                 Vector<double>       &forces,
                 const double          tolerance,
                 const unsigned int    max_sweeps,
                 std::vector<double>  *normal_velocity = nullptr);

  /**
   * The status of contact @p c in the solution @p forces.
   */
  ContactStatus
  contact_status(const ContactProblem &problem,
                 const Vector<double> &forces,
                 const unsigned int    c);
} // namespace mpmcd

#endif
