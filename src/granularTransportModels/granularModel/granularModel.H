/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::granularModel

Description
    The granular pseudo-fluid of granularPimpleFoam: an incompressible
    transport model (the dictionary constant/transportProperties) whose
    kinematic viscosity nu comes from a run-time selectable
    granularViscosityLaw, and which owns the granular temperature theta and
    its equation when the law needs it (Artoni, Santomaso & Canu, Chem. Eng.
    Sci. 64, 2009, eq. 7), as OpenFOAM's kineticTheoryModel owns Theta:

    \f[
        \frac{3}{2}\left(\ddt{\theta} + \div(\phi\,\theta)\right)
          = \laplacian{d_p^2 k'}{\theta}
          + |\dot\gamma| \left(\nu |\dot\gamma| - \mu \max(p, 0)\right)
    \f]

    where
    \vartable
        \theta       | granular temperature [m2/s2] (0/theta)
        |\dot\gamma| | shear rate sqrt(2)|symm(grad U)| [1/s]
        p            | physical kinematic pressure [m2/s2], looked up from
                       the registry (field p of the solver)
        d_p, k', \mu | particle diameter, conductivity coefficient,
                       friction coefficient
    \endvartable

    Everything is kinematic (divided by the constant bulk density rho).

    correct() solves the theta equation (if the law needs theta and
    solveTheta is on) and then updates nu; granularPimpleFoam calls it in
    each outer corrector after the pressure correctors.  Shear heating
    nu |gd|^2 is explicit, or with linearisedHeating Newton-linearised in
    theta with the law's derivative dnu/dtheta = -nu theta_a/theta^2
    (granularViscosityLaw::thetaActivation()); at convergence the two parts
    of the linearisation cancel, so the steady state is that of the
    explicit form.  Frictional cooling is implicit, (mu max(p,0)|gd|/theta_old)
    theta, which keeps theta positive.  theta is bounded below by thetaMin
    (the number of cells at the floor is reported); theta above thetaMax is
    a runaway and stops the run before anything is written at that time.

    The local source can be under-relaxed on its own, for a steady
    iteration: with a factor alpha_s for thetaSource in fvSolution's
    relaxationFactors equations (thetaSourceFinal in the final outer
    corrector), beta (theta_k - theta) c with beta = 1/alpha_s - 1 is added
    to the source, where c is its implicit coefficient (cooling and the
    linearised heating) and theta_k the value before the solve.  Like a local
    pseudo time step it damps theta where the source is stiff, in the shear
    bands, and not where theta is only carried and conducted, which a
    relaxation of the whole equation (the factor of theta) slows down too.
    At convergence the term vanishes: it moves the path, not the steady
    state (docs/performance.md).  As for any equation, a `default` entry
    or a regular expression of relaxationFactors equations that matches
    thetaSource applies to it too; in a transient with few outer
    correctors the relaxation, like any, changes the time history.

    The transport terms of the theta equation follow fvSchemes (ddt(theta),
    div(phi,theta), laplacian(thetaDiffusivity,theta)).  When these are the
    silo's, Euler or steadyState, Gauss upwind and Gauss linear uncorrected,
    on a static mesh, the matrix is assembled in one pass over the faces,
    with the coefficients the operators give (the same numbers; the log says
    which way at the start, and DebugSwitches { granularModel 1; } compares
    the two in every solve); any other entry takes the operators.

    Every keyword of transportProperties and of the law's sub-dictionary is
    checked: a missing or non-positive parameter, wrong dimensions, or an
    unknown keyword (with the closest valid one named) stops the run with a
    FatalIOError naming the keyword and the file.  With a law that has no
    theta (muI) the theta-equation keywords are errors too, and no 0/theta
    is read.

Usage
    constant/transportProperties:
    \table
        Property        | Description                         | Required | Default
        viscosityLaw    | exponential or muI                  | yes |
        <law>Coeffs     | the law's coefficients (law's header) | yes |
        rho             | bulk density [kg/m3]                | yes |
        dp              | particle diameter [m]               | yes |
        writeNu         | write nu at write times             | no  | false
        writeStrainRate | write gammaDot at write times       | no  | false
    \endtable
    and, for a law that needs theta (exponential):
    \table
        Property          | Description                       | Required | Default
        mu                | friction coefficient [-]          | yes |
        kPrime            | theta conductivity k'/(dp^2) [1/s] | yes |
        thetaMin          | floor of theta [m2/s2]            | no  | 1e-4
        thetaMax          | runaway limit of theta [m2/s2]    | no  | 100
        solveTheta        | false: theta (and nu) frozen      | no  | true
        linearisedHeating | Newton-linearised shear heating   | no  | false
    \endtable

    Example (the paper's Table 1):
    \verbatim
    viscosityLaw    exponential;

    rho             [1 -3 0 0 0 0 0] 1000;
    dp              [0 1 0 0 0 0 0]  0.003;
    mu              [0 0 0 0 0 0 0]  0.3;
    kPrime          [0 0 -1 0 0 0 0] 1;
    thetaMin        [0 2 -2 0 0 0 0] 1e-4;
    linearisedHeating yes;
    writeNu         true;

    exponentialCoeffs
    {
        eta0        [0 0 -1 0 0 0 0] 1;
        thetaStar   [0 2 -2 0 0 0 0] 10;
        nuMax       [0 2 -1 0 0 0 0] 1e4;
    }
    \endverbatim

    system/fvSolution, a steady iteration (the silo's fvSolution.steady):
    \verbatim
    relaxationFactors
    {
        equations
        {
            theta               0.7;    // the whole equation
            thetaFinal          0.7;
            thetaSource         0.2;    // heating and cooling alone
            thetaSourceFinal    0.2;
        }
    }
    \endverbatim

    In code (constant/turbulenceProperties: simulationType laminar):
    \verbatim
        granularModel granular(U, phi);
        autoPtr<incompressible::turbulenceModel> turbulence
        (
            incompressible::turbulenceModel::New(U, phi, granular)
        );
        ...
        granular.correct();     // in the outer corrector
    \endverbatim

SourceFiles
    granularModel.C
    granularModelThetaTransport.C

\*---------------------------------------------------------------------------*/

#ifndef granularModel_H
#define granularModel_H

#include "incompressible/transportModel/transportModel.H"
#include "IOdictionary.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "fvMatricesFwd.H"
#include "granularViscosityLaw.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                        Class granularModel Declaration
\*---------------------------------------------------------------------------*/

class granularModel
:
    public IOdictionary,
    public transportModel
{
    // Private Data

        //- Velocity
        const volVectorField& U_;

        //- Face flux
        const surfaceScalarField& phi_;

        //- Bulk density [kg/m3]
        dimensionedScalar rho_;

        //- Particle diameter [m]
        dimensionedScalar dp_;

        //- Friction coefficient of the cooling [-]
        dimensionedScalar mu_;

        //- Conductivity coefficient: the theta diffusivity is dp^2 kPrime
        dimensionedScalar kPrime_;

        //- Floor of theta: a documented bound (nu there is at the law's cap)
        dimensionedScalar thetaMin_;

        //- Ceiling of theta: exceeding it is a failure (runaway heating)
        dimensionedScalar thetaMax_;

        //- false: theta (and with it nu) frozen at the initial field
        bool solveTheta_;

        //- Newton-linearised shear heating
        bool linearisedHeating_;

        //- The viscosity law
        autoPtr<granularViscosityLaw> law_;

        //- Granular temperature [m2/s2], if the law needs it
        autoPtr<volScalarField> thetaPtr_;

        //- Shear rate |gd| = sqrt(2)|symm(grad U)| [1/s]
        volScalarField gammaDot_;

        //- Kinematic viscosity [m2/s]
        volScalarField nu_;

        //- How the transport part of the theta equation is built
        enum class thetaSchemes { unknown, general, euler, steady };

        //- The way last reported in the log
        mutable thetaSchemes thetaSchemesReported_;


    // Private Member Functions

        //- Read and check the parameters (not the law's coefficients)
        void readParameters();

        //- The shear rate from the current U, in place
        void correctGammaDot(const volTensorField& gradU);

        //- theta > 0 everywhere (cells and boundary faces), else FatalError
        void checkTheta() const;

        //- The relaxation factor of theta's local source (fvSolution
        //  relaxationFactors equations thetaSource, or thetaSourceFinal in
        //  the final iteration), 1 without one; outside (0, 1] a
        //  FatalIOError
        scalar sourceRelaxationFactor(const bool finalIter) const;

        //- The way fvSchemes' entries for theta allow: the silo's schemes
        //  (Euler or steadyState, Gauss upwind, Gauss linear uncorrected)
        //  on a static mesh, else general
        thetaSchemes thetaSchemesSelected
        (
            const dimensionedScalar& diffusivity
        ) const;

        //- (3/2)(ddt(theta) + div(phi, theta)) - laplacian(D, theta) by
        //  the fvSchemes-selected operators
        tmp<fvScalarMatrix> thetaTransportGeneral
        (
            const dimensionedScalar& diffusivity
        ) const;

        //- The same, with the silo's schemes, assembled in one pass over
        //  the faces (without the time derivative if not transient)
        tmp<fvScalarMatrix> thetaTransportAssembled
        (
            const dimensionedScalar& diffusivity,
            const bool transient
        ) const;

        //- The transport part of the theta equation
        //  (granularModelThetaTransport.C); with debug, the assembled one
        //  is compared with the general one in the log
        tmp<fvScalarMatrix> thetaTransport
        (
            const dimensionedScalar& diffusivity
        ) const;

        //- Solve the theta equation
        void solveThetaEqn();

        //- nu from the law
        void correctNu();


public:

    //- Runtime type information
    TypeName("granularModel");


    // Constructors

        //- Construct from the velocity and the face flux
        granularModel
        (
            const volVectorField& U,
            const surfaceScalarField& phi
        );

        //- No copy construct
        granularModel(const granularModel&) = delete;

        //- No copy assignment
        void operator=(const granularModel&) = delete;


    //- Destructor
    virtual ~granularModel() = default;


    // Member Functions

        //- Bulk density
        const dimensionedScalar& rho() const
        {
            return rho_;
        }

        //- Particle diameter
        const dimensionedScalar& dp() const
        {
            return dp_;
        }

        //- Velocity
        const volVectorField& U() const
        {
            return U_;
        }

        //- Does the model have (and solve) theta?
        bool hasTheta() const
        {
            return thetaPtr_.valid();
        }

        //- The granular temperature (FatalError if the law has none)
        const volScalarField& theta() const;

        //- The shear rate of the last correct()
        const volScalarField& gammaDot() const
        {
            return gammaDot_;
        }

        //- The physical kinematic pressure p from the registry
        const volScalarField& p() const;

        //- The viscosity law
        const granularViscosityLaw& law() const
        {
            return *law_;
        }

        //- Return the laminar viscosity
        virtual tmp<volScalarField> nu() const
        {
            return nu_;
        }

        //- Return the laminar viscosity for patch
        virtual tmp<scalarField> nu(const label patchi) const
        {
            return nu_.boundaryField()[patchi];
        }

        //- Solve theta (if any, and solveTheta), then update nu
        virtual void correct();

        //- Re-read transportProperties (when it was modified)
        virtual bool read();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
