/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
-------------------------------------------------------------------------------
Class
    Foam::viscosityModels::granularTemperature

Group
    grpIncompressibleViscosityModels

Description
    Viscosity of a dense granular pseudo-fluid that depends exponentially on
    the granular temperature theta (Artoni, Santomaso & Canu, Chem. Eng. Sci.
    64, 2009, eq. 6):

    \f[
        \nu = \min\left(d_p^2 \eta_0 \exp(\theta^* / \theta),\ \nu_{max}\right)
    \f]

    where
    \vartable
        \nu       | kinematic viscosity eta/rho [m2/s]
        d_p       | particle diameter [m]
        \eta_0    | viscosity rate coefficient [1/s]
        \theta^*  | activation granular temperature [m2/s2]
        \theta    | granular temperature [m2/s2], looked up from the registry
        \nu_{max} | regularisation cap [m2/s]
    \endvartable

    nuMax caps the viscosity of jammed (cold) regions.  It is a documented
    regularisation: results must be read where nu < nuMax (see
    docs/numerics.md).  The cap is applied in log space, so that a very small
    theta gives nuMax without a floating-point overflow in exp().

    theta is looked up by name (thetaName, default theta) from the registry:
    the solver must create it before the transport model.  A missing theta, or
    theta <= 0 anywhere (cells or boundary faces), stops the run with an error
    naming the field, the place and the time.

    dp is read from the top level of the transportProperties dictionary,
    because the granular temperature equation of granularPimpleFoam uses it
    too.  The other coefficients are read from granularTemperatureCoeffs (or
    from the top level, if there is no such sub-dictionary).  Every one must be
    > 0: otherwise a FatalIOError names the keyword and the file.

Usage
    In constant/transportProperties:
    \table
        Property       | Description                     | Required | Default
        transportModel | granularTemperature             | yes |
        dp             | particle diameter [m]           | yes |
        eta0           | rate coefficient [1/s]          | yes |
        thetaStar      | activation temperature [m2/s2]  | yes |
        nuMax          | viscosity cap [m2/s]            | yes |
        thetaName      | name of the theta field         | no  | theta
        writeNu        | write nu at write times         | no  | false
    \endtable

    Example (the paper's Table 1):
    \verbatim
    transportModel  granularTemperature;

    dp              [0 1 0 0 0 0 0] 0.003;

    granularTemperatureCoeffs
    {
        eta0        [0 0 -1 0 0 0 0] 1;
        thetaStar   [0 2 -2 0 0 0 0] 10;
        nuMax       [0 2 -1 0 0 0 0] 1e4;
        writeNu     true;
    }
    \endverbatim

SourceFiles
    granularTemperature.C

\*---------------------------------------------------------------------------*/

#ifndef granularTemperature_H
#define granularTemperature_H

#include "viscosityModel.H"
#include "dimensionedScalar.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{

/*---------------------------------------------------------------------------*\
                     Class granularTemperature Declaration
\*---------------------------------------------------------------------------*/

class granularTemperature
:
    public viscosityModel
{
    // Private Data

        //- Particle diameter [m]
        dimensionedScalar dp_;

        //- Rate coefficient [1/s]
        dimensionedScalar eta0_;

        //- Activation granular temperature [m2/s2]
        dimensionedScalar thetaStar_;

        //- Viscosity cap [m2/s]
        dimensionedScalar nuMax_;

        //- Name of the granular temperature field
        word thetaName_;

        //- The viscosity field
        volScalarField nu_;


    // Private Member Functions

        //- Read and check the coefficients
        void readCoeffs(const dictionary& viscosityProperties);

        //- The granular temperature, checked: exists and is > 0
        const volScalarField& theta() const;

        //- Calculate the viscosity from the current theta, in place
        void calcNu();


public:

    //- Runtime type information
    TypeName("granularTemperature");


    // Constructors

        //- Construct from components
        granularTemperature
        (
            const word& name,
            const dictionary& viscosityProperties,
            const volVectorField& U,
            const surfaceScalarField& phi
        );


    //- Destructor
    virtual ~granularTemperature() = default;


    // Member Functions

        //- Particle diameter
        const dimensionedScalar& dp() const
        {
            return dp_;
        }

        //- Viscosity cap
        const dimensionedScalar& nuMax() const
        {
            return nuMax_;
        }

        //- Activation granular temperature
        const dimensionedScalar& thetaStar() const
        {
            return thetaStar_;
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

        //- Correct the laminar viscosity from the current theta
        virtual void correct()
        {
            calcNu();
        }

        //- Read transportProperties dictionary
        virtual bool read(const dictionary& viscosityProperties);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
